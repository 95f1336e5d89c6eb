# vrths_controllers: the table controller laws (plain C++/Eigen, unaware of
# Simbody and of the loop that runs them), the registry that finds them by
# name, and runtime plug-in loading.
file(GLOB VRTHS_CONTROLLERS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(vrths_controllers STATIC ${VRTHS_CONTROLLERS_SOURCES})
target_link_libraries(vrths_controllers PUBLIC vrths_models ${CMAKE_DL_LIBS})
target_compile_options(vrths_controllers PRIVATE ${VRTHS_WARNINGS})

# The sampled loop (sensors, faults, interlocks, stop requests) and its one
# Simbody adapter.
add_subdirectory(loop)

# Example runtime plug-in, built as a shared library.
add_subdirectory(plugins/extrapolation)
