# Example controller plug-in (template for your own): a MODULE library that
# speaks the C ABI of controllers/plugin/vrths_plugin.h through its C++
# wrapper, so it links nothing of vrths; vrths::plugin gives it the ABI's
# headers and flags.
#
# In the vrths tree it is built with the rest. Out of the tree, against an
# installed vrths (cmake --install build --prefix P):
#   cmake -S controllers/plugins/extrapolation -B build-plugin -DCMAKE_PREFIX_PATH=P
#   cmake --build build-plugin
#   P/bin/vrths chirp --plugin build-plugin/libvrths_extrapolation.so --controller extrap
cmake_minimum_required(VERSION 3.16)
project(vrths_plugin_extrapolation LANGUAGES CXX)
if(NOT TARGET vrths::plugin)
  find_package(vrths REQUIRED)
endif()

add_library(vrths_plugin_extrapolation MODULE extrapolation.cpp)
target_link_libraries(vrths_plugin_extrapolation PRIVATE vrths::plugin)
target_compile_options(vrths_plugin_extrapolation PRIVATE ${VRTHS_WARNINGS})
set_target_properties(vrths_plugin_extrapolation PROPERTIES PREFIX "lib" OUTPUT_NAME "vrths_extrapolation")
