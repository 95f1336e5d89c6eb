cmake_minimum_required(VERSION 3.16)
project(vrths VERSION 0.1.0 LANGUAGES CXX)

# vrths: virtual real-time hybrid simulation of vehicle-bridge coupling on a
# hydraulic shaking table (Simbody plant, Eigen reference model, controllers).

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

# Simbody's StateImpl.h changes its layout under NDEBUG: vrths defines
# NDEBUG exactly when the Simbody it links was built with it. Debian's
# binary (the default) was built without: optimize, but never define NDEBUG.
# The fast Simbody (scripts/install-deps.sh --fast-simbody, found by itself
# or named by -DVRTHS_SIMBODY_DIR) was built Release: build with NDEBUG.
# cmake/VrthsSimbody.cmake finds it, sets the flags and stops the configure
# on a mismatch (docs/TESTING.md).
set(CMAKE_CXX_FLAGS_RELEASE "-O2")
include(cmake/VrthsSimbody.cmake)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost REQUIRED COMPONENTS program_options)
find_package(nlohmann_json 3 REQUIRED)
# NLopt (Debian libnlopt-dev; its C++ header nlopt.hpp from libnlopt-cxx-dev):
# the derivative-free search of `vrths tune`.
find_package(NLopt REQUIRED)
# MPI (Open MPI from Debian, scripts/install-deps.sh) spreads `vrths sweep`
# over ranks; without it the sweep runs on the local cores only.
find_package(MPI COMPONENTS CXX)
if(NOT MPI_CXX_FOUND)
  message(WARNING "MPI not found: vrths sweep will run on the local cores only")
endif()

# Project warnings (Simbody's headers are included as SYSTEM, so quiet).
# CI builds with VRTHS_WERROR=ON so that a new warning fails the build; off
# by default, since another compiler may warn where GCC 12 does not.
set(VRTHS_WARNINGS -Wall -Wextra -Wno-unused-parameter)
option(VRTHS_WERROR "Treat warnings in vrths's own code as errors" OFF)
if(VRTHS_WERROR)
  list(APPEND VRTHS_WARNINGS -Werror)
endif()

# Sanitizers: -DVRTHS_SANITIZE=address,undefined builds everything of vrths
# (libraries, binary, Python module, test plug-ins) with AddressSanitizer and
# UndefinedBehaviorSanitizer; any report stops the process (no recovery), so
# a finding fails its test. scripts/sanitize.sh builds build-sanitize this way
# and runs the whole suite (docs/TESTING.md). The libraries it links (Simbody,
# OSMesa, MPI) are not instrumented. The link flag goes with vrths_simbody's
# interface, so a program built against an installed sanitized vrths links
# the sanitizer runtime too.
set(VRTHS_SANITIZE "" CACHE STRING "Sanitizers to build with, e.g. address,undefined (empty: none)")
if(VRTHS_SANITIZE)
  set(VRTHS_SANITIZE_FLAGS -fsanitize=${VRTHS_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_compile_options(${VRTHS_SANITIZE_FLAGS})
  add_link_options(-fsanitize=${VRTHS_SANITIZE})
endif()

# Everything that includes Simbody's headers links vrths_simbody, which also
# carries the NDEBUG rule to code built against an installed vrths: -UNDEBUG
# for Debian's Simbody (it comes after the build type's -DNDEBUG on the
# command line), -DNDEBUG for the fast one. Installed, the include and link
# directories come with Simbody's own imported targets
# (find_dependency(Simbody) in vrthsConfig.cmake, hinted to the same prefix),
# and the binaries keep the fast Simbody's library directory as their RPATH
# (Debian's libraries have the same soname).
if(VRTHS_SIMBODY_NDEBUG)
  set(VRTHS_NDEBUG_RULE -DNDEBUG)
  list(APPEND CMAKE_INSTALL_RPATH ${Simbody_LIB_DIR})
else()
  set(VRTHS_NDEBUG_RULE -UNDEBUG)
endif()
add_library(vrths_simbody INTERFACE)
target_include_directories(vrths_simbody SYSTEM INTERFACE $<BUILD_INTERFACE:${Simbody_INCLUDE_DIR}>)
target_link_libraries(vrths_simbody INTERFACE ${Simbody_LIBRARIES})
target_link_directories(vrths_simbody INTERFACE $<BUILD_INTERFACE:${Simbody_LIB_DIR}>)
target_compile_options(vrths_simbody INTERFACE $<$<COMPILE_LANGUAGE:CXX>:${VRTHS_NDEBUG_RULE}>)
if(VRTHS_SANITIZE)
  target_link_options(vrths_simbody INTERFACE -fsanitize=${VRTHS_SANITIZE})
endif()

# What a controller plug-in compiles against: the C ABI's headers
# (controllers/plugin/vrths_plugin.h, C; vrths_plugin.hpp, its header-only
# C++ wrapper), nothing to link: a plug-in shares no C++ type with the host,
# only the C table it returns from vrths_plugin_entry. Its other symbols are
# hidden (two plug-ins' inline wrapper code stays apart). The same target in
# the tree and installed (vrths::plugin), so the example plug-in builds both
# ways.
add_library(vrths_plugin INTERFACE)
add_library(vrths::plugin ALIAS vrths_plugin)
target_include_directories(vrths_plugin INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_compile_features(vrths_plugin INTERFACE cxx_std_17)
target_compile_options(vrths_plugin INTERFACE -fvisibility=hidden
                       $<$<COMPILE_LANGUAGE:CXX>:-fvisibility-inlines-hidden>)

# The fuzz build (tests/fuzz, scripts/fuzz.sh): a build tree of its own,
# configured with CC=clang CXX=clang++ -DVRTHS_FUZZ=ON -DBUILD_TESTING=OFF.
# All of vrths's code is instrumented for libFuzzer's coverage and checked
# by AddressSanitizer and UndefinedBehaviorSanitizer (UB aborts: libFuzzer
# reports it as a crash). NDEBUG stays undefined (Debian's Simbody).
option(VRTHS_FUZZ "Build the libFuzzer harnesses of tests/fuzz (needs clang)" OFF)
if(VRTHS_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "VRTHS_FUZZ=ON needs clang (libFuzzer): configure a build tree of its own with "
                        "CC=clang CXX=clang++ (scripts/fuzz.sh does); this one uses ${CMAKE_CXX_COMPILER_ID}")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(models)
add_subdirectory(bridge)
add_subdirectory(controllers)
add_subdirectory(forces)
add_subdirectory(render)
add_subdirectory(apps)

# --- Install: the binary, the libraries, their headers, a package config ---
# `cmake --install build --prefix P` lays out
#   P/bin/vrths
#   P/lib/libvrths_*.a, P/lib/vrths/plugins/libvrths_extrapolation.so
#   P/include/vrths/{models,bridge,controllers,...}/*.h  (the source tree's paths)
#   P/lib/cmake/vrths/vrthsConfig.cmake, its version file and exported targets
# so that `find_package(vrths)` gives vrths::plugin (plug-ins), vrths::runs
# (the run API) and every library below it; vrths::render and vrths::apps
# are the components `render` and `apps`, whose dependencies (OSMesa,
# PLplot, libpng; Boost.Program_options, MPI) a plug-in should not need.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set(VRTHS_INSTALL_INCLUDEDIR ${CMAKE_INSTALL_INCLUDEDIR}/vrths)
set(VRTHS_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/vrths)

# Each export set with the source folders whose headers its libraries own.
# A new library goes into one of these lists (configure fails otherwise).
set(VRTHS_EXPORT_core vrths_simbody vrths_plugin vrths_models vrths_bridge vrths_controllers vrths_loop
    vrths_loop_simbody vrths_forces vrths_engines vrths_link vrths_runs vrths)
set(VRTHS_HEADERS_core models bridge controllers controllers/plugin controllers/loop forces apps/engines apps/link apps/runs)
set(VRTHS_EXPORT_render vrths_render)
set(VRTHS_HEADERS_render render)
set(VRTHS_EXPORT_apps vrths_identify vrths_reports vrths_apps)
set(VRTHS_HEADERS_apps apps/identify apps/reports apps/cli)

function(vrths_check_exported dir)
  get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  foreach(t IN LISTS targets)
    get_target_property(type ${t} TYPE)
    if(type STREQUAL "STATIC_LIBRARY" AND NOT t IN_LIST VRTHS_EXPORT_core
       AND NOT t IN_LIST VRTHS_EXPORT_render AND NOT t IN_LIST VRTHS_EXPORT_apps)
      message(FATAL_ERROR "library ${t} is in no export set of the top CMakeLists.txt")
    endif()
  endforeach()
  get_property(subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
  foreach(d IN LISTS subdirs)
    vrths_check_exported(${d})
  endforeach()
endfunction()
vrths_check_exported(${PROJECT_SOURCE_DIR})

foreach(set core render apps)
  foreach(t IN LISTS VRTHS_EXPORT_${set})
    string(REGEX REPLACE "^vrths_" "" name ${t})
    set_target_properties(${t} PROPERTIES EXPORT_NAME ${name})
  endforeach()
  install(TARGETS ${VRTHS_EXPORT_${set}} EXPORT vrths_${set}
          RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          INCLUDES DESTINATION ${VRTHS_INSTALL_INCLUDEDIR})
  install(EXPORT vrths_${set} NAMESPACE vrths:: FILE vrths_${set}Targets.cmake
          DESTINATION ${VRTHS_INSTALL_CMAKEDIR})
  foreach(dir IN LISTS VRTHS_HEADERS_${set})
    file(GLOB headers CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/${dir}/*.h ${PROJECT_SOURCE_DIR}/${dir}/*.hpp)
    install(FILES ${headers} DESTINATION ${VRTHS_INSTALL_INCLUDEDIR}/${dir})
  endforeach()
endforeach()
install(TARGETS vrths_plugin_extrapolation LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/vrths/plugins)
# The RTHS benchmark's data, also compiled into vrths_bridge (bridge/CMakeLists.txt).
install(DIRECTORY studies/benchmark/ DESTINATION ${CMAKE_INSTALL_DATADIR}/vrths/benchmark)
# The MATLAB/Octave toolbox (addpath PREFIX/share/vrths/matlab).
install(DIRECTORY apps/matlab/ DESTINATION ${CMAKE_INSTALL_DATADIR}/vrths/matlab FILES_MATCHING PATTERN "*.m")
# The same in the build tree, beside build/apps/vrths as beside PREFIX/bin/vrths
# (`vrths --version` names it: BIN/../share/vrths/matlab).
file(GLOB VRTHS_MATLAB_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/apps/matlab/*.m)
add_custom_target(vrths_matlab ALL
                  COMMAND ${CMAKE_COMMAND} -E make_directory ${PROJECT_BINARY_DIR}/share/vrths/matlab
                  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${VRTHS_MATLAB_FILES} ${PROJECT_BINARY_DIR}/share/vrths/matlab
                  COMMENT "the MATLAB/Octave toolbox in build/share/vrths/matlab")

# The package config: what the exported targets need, found again on the
# user's side. Written here rather than from a .cmake.in so the repository's
# top level keeps its folders; configure_package_config_file substitutes
# @VAR@ and leaves ${...} to the user's CMake.
if(TARGET nlohmann_json::nlohmann_json)
  set(VRTHS_NEEDS_NLOHMANN_JSON TRUE)
else()
  set(VRTHS_NEEDS_NLOHMANN_JSON FALSE)
endif()
if(MPI_CXX_FOUND)
  set(VRTHS_NEEDS_MPI TRUE)
else()
  set(VRTHS_NEEDS_MPI FALSE)
endif()
file(WRITE ${PROJECT_BINARY_DIR}/vrthsConfig.cmake.in [=[
# vrths @PROJECT_VERSION@ package config.
#   find_package(vrths REQUIRED)                            vrths::plugin, vrths::runs, ...
#   find_package(vrths REQUIRED COMPONENTS render apps)     also vrths::render, vrths::apps
# Code built against vrths defines NDEBUG exactly when the Simbody vrths was
# built with did (Simbody changes its State layout under NDEBUG); the targets
# add @VRTHS_NDEBUG_RULE@ (Simbody: @VRTHS_SIMBODY_BUILD@ in @Simbody_ROOT_DIR@).
@PACKAGE_INIT@
include(CMakeFindDependencyMacro)
find_dependency(Threads)
find_dependency(Eigen3 3.3 NO_MODULE)
find_dependency(Simbody HINTS "@Simbody_DIR@")
find_dependency(NLopt)
find_dependency(PkgConfig)
if(NOT TARGET PkgConfig::MATIO)
  pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)  # vrths::runs writes MAT-files with libmatio
endif()
if(@VRTHS_NEEDS_NLOHMANN_JSON@)
  find_dependency(nlohmann_json 3)
endif()
include("${CMAKE_CURRENT_LIST_DIR}/vrths_coreTargets.cmake")

set(_vrths_components ${vrths_FIND_COMPONENTS})
if(apps IN_LIST _vrths_components)
  list(APPEND _vrths_components render)  # vrths::apps links vrths::render
endif()
set(vrths_render_FOUND FALSE)
set(vrths_apps_FOUND FALSE)
if(render IN_LIST _vrths_components)
  find_dependency(PkgConfig)
  find_dependency(PNG)
  if(NOT TARGET PkgConfig::OSMESA)
    pkg_check_modules(OSMESA QUIET IMPORTED_TARGET osmesa)
  endif()
  if(NOT TARGET PkgConfig::PLPLOT)
    pkg_check_modules(PLPLOT QUIET IMPORTED_TARGET plplot)
  endif()
  if(TARGET PkgConfig::OSMESA AND TARGET PkgConfig::PLPLOT)
    include("${CMAKE_CURRENT_LIST_DIR}/vrths_renderTargets.cmake")
    set(vrths_render_FOUND TRUE)
  endif()
endif()
if(apps IN_LIST _vrths_components AND vrths_render_FOUND)
  find_dependency(Boost COMPONENTS program_options)
  if(@VRTHS_NEEDS_MPI@)
    find_dependency(MPI COMPONENTS CXX)
  endif()
  include("${CMAKE_CURRENT_LIST_DIR}/vrths_appsTargets.cmake")
  set(vrths_apps_FOUND TRUE)
endif()
unset(_vrths_components)
check_required_components(vrths)
]=])
configure_package_config_file(${PROJECT_BINARY_DIR}/vrthsConfig.cmake.in ${PROJECT_BINARY_DIR}/vrthsConfig.cmake
                              INSTALL_DESTINATION ${VRTHS_INSTALL_CMAKEDIR})
# 0.x: a minor version may change the library API; a plug-in depends on its
# C ABI version only (VRTHS_PLUGIN_ABI_VERSION, controllers/plugin/vrths_plugin.h).
write_basic_package_version_file(${PROJECT_BINARY_DIR}/vrthsConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/vrthsConfig.cmake ${PROJECT_BINARY_DIR}/vrthsConfigVersion.cmake
        DESTINATION ${VRTHS_INSTALL_CMAKEDIR})

# --- The Debian package: `cpack -G DEB` in the build tree -------------------
# vrths_VERSION_ARCH.deb with everything `cmake --install` lays out under
# /usr (binary, plug-in, headers and libraries for plug-ins and programs,
# the Python module, the MATLAB/Octave toolbox, the man page, the bash
# completion). dpkg-shlibdeps finds the libraries the binary and the module
# link (Simbody, Boost, MPI, PLplot, OSMesa, matio, NLopt ...); declared by
# hand: what is loaded at run time or interpreted (PLplot's cairo driver for
# the figures, python3 and NumPy for the module). scripts/check-deb.sh
# installs it on a fresh Debian 12 root. Built against the fast Simbody of
# /opt (install-deps.sh --fast-simbody) it would need that Simbody too,
# which no Debian package provides: package a build on Debian's libsimbody.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME vrths)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "virtual real-time hybrid simulation of vehicle-bridge coupling on a hydraulic shaking table")
set(CPACK_PACKAGE_CONTACT "vrths maintainers <vrths@localhost>")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "plplot-driver-cairo")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "bash-completion")  # loads share/bash-completion/completions/vrths
if(VRTHS_PYTHON_DEB_DEPENDS AND TARGET vrths_python)
  string(APPEND CPACK_DEBIAN_PACKAGE_DEPENDS ", ${VRTHS_PYTHON_DEB_DEPENDS}")
endif()
if(NOT VRTHS_SIMBODY_BUILD STREQUAL "debian-binary")
  message(STATUS "cpack -G DEB: this build uses Simbody from ${Simbody_ROOT_DIR}, which no Debian package "
                 "provides; the .deb would not install on a fresh Debian")
endif()
include(CPack)

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
if(VRTHS_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
