# vrths_engines: the two plant engines (the Simbody multibody plant with its
# sampled-loop event handler, and the Eigen reference model's RK4 loop).
add_library(vrths_engines STATIC SimbodyPlant.cpp SimbodyStandardPlant.cpp SampledStandard.cpp Engines.cpp)
target_link_libraries(vrths_engines PUBLIC vrths_controllers_simbody vrths_forces vrths_models)
target_compile_options(vrths_engines PRIVATE ${VRTHS_WARNINGS})
