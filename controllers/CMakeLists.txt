# vrths_controllers: controller laws (plain C++/Eigen, unaware of Simbody), the
# registry that finds them by name, runtime plug-in loading, and the sampled
# loop (sensors, noise, zero-order hold, recording) shared by both engines.
file(GLOB VRTHS_CONTROLLERS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER VRTHS_CONTROLLERS_SOURCES EXCLUDE REGEX ".*/Simbody[^/]*\\.cpp$")
add_library(vrths_controllers STATIC ${VRTHS_CONTROLLERS_SOURCES})
target_link_libraries(vrths_controllers PUBLIC vrths_models ${CMAKE_DL_LIBS})
target_compile_options(vrths_controllers PRIVATE ${VRTHS_WARNINGS})

# vrths_controllers_simbody: the one adapter that runs the sampled loop as a
# Simbody periodic event handler.
add_library(vrths_controllers_simbody STATIC SimbodySampledLoopHandler.cpp)
target_link_libraries(vrths_controllers_simbody PUBLIC vrths_controllers vrths_simbody)
target_compile_options(vrths_controllers_simbody PRIVATE ${VRTHS_WARNINGS})

# Example runtime plug-in, built as a shared library.
add_subdirectory(plugins/extrapolation)
