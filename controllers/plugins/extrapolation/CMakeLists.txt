# Example controller plug-in (template for your own): a MODULE library that
# resolves vrths's symbols from the host binary at load time.
add_library(vrths_plugin_extrapolation MODULE extrapolation.cpp)
target_include_directories(vrths_plugin_extrapolation PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(vrths_plugin_extrapolation PRIVATE Eigen3::Eigen)
target_compile_options(vrths_plugin_extrapolation PRIVATE ${VRTHS_WARNINGS})
set_target_properties(vrths_plugin_extrapolation PROPERTIES PREFIX "lib" OUTPUT_NAME "vrths_extrapolation")
