# vrths_engines: the plant engines that advance a plant between the samples
# of the sampled loop: the Simbody multibody plant (forces/ elements, the
# loop's event-handler adapter) and the Eigen reference model's RK4 loop,
# each also for the standard vehicle-bridge model.
add_library(vrths_engines STATIC SimbodyPlant.cpp SimbodyStandardPlant.cpp SampledStandard.cpp Engines.cpp
                          ReferenceEngine.cpp StandardEngines.cpp SimbodyEngine.cpp SimbodyBuild.cpp
                          SimbodySpecimen.cpp FixedStepLoop.cpp)
target_link_libraries(vrths_engines PUBLIC vrths_loop_simbody vrths_forces vrths_bridge vrths_models)
target_compile_options(vrths_engines PRIVATE ${VRTHS_WARNINGS})
# Which Simbody the configure found (cmake/VrthsSimbody.cmake), for SimbodyBuild.h.
set_source_files_properties(SimbodyBuild.cpp PROPERTIES COMPILE_DEFINITIONS
                            VRTHS_SIMBODY_BUILD="${VRTHS_SIMBODY_BUILD}")
