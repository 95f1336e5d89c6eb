# vrths tests: GoogleTest under CTest; physics checked against independent
# results (analytical solutions, the Eigen reference model, docs/MODEL.md facts).
#
# Three executables, one CTest label each (`ctest -L unit` ...), each linking
# only the libraries its tests exercise:
#   unit         models, bridge, controllers, the loop, forces; in process,
#                never the binary (TestSupport.h's runVrths is not compiled)
#   integration  the engines, the run API and render in process; some also
#                run the binary to compare its outputs end to end
#   cli          the commands: drive the binary (options, exit statuses,
#                outputs); link vrths_apps for the Cli.h parsing and the
#                child processes of apps/cli/Process.h
# A file that includes an apps/cli header is a cli test (test_text_json.cpp
# tests Process.h's children beside the models/ helpers and the sweep's
# records; test_safety_output.cpp starts and signals the binary).
# Every tests/test_*.cpp is in exactly one list (configure fails otherwise);
# a listed file that is not there yet is skipped.
find_package(GTest REQUIRED)
include(GoogleTest)

set(VRTHS_UNIT_TESTS
    test_bridge.cpp test_command_hold.cpp test_controllers.cpp test_csv_format.cpp test_forces.cpp
    test_formulas.cpp test_frequency_metrics.cpp test_tunables.cpp)
set(VRTHS_INTEGRATION_TESTS
    test_closed_loop.cpp test_engines.cpp test_identify.cpp test_matfile.cpp test_plant.cpp test_realtime.cpp test_render.cpp test_run_api.cpp test_run_hooks.cpp
    test_safety_faults.cpp test_safety_limits.cpp test_train.cpp
    test_track.cpp test_train_vehicles.cpp test_vbi.cpp)
set(VRTHS_CLI_TESTS
    test_cli.cpp test_config.cpp test_controller_runs.cpp test_docs_parameters.cpp test_docs_readme.cpp test_link.cpp test_openfresco.cpp test_robustness.cpp
    test_safety_input.cpp test_safety_output.cpp test_simbody_build.cpp test_survive.cpp test_sweep.cpp test_text_json.cpp
    test_track_cli.cpp test_tune.cpp)
list(APPEND VRTHS_UNIT_TESTS test_ini.cpp test_parse_format.cpp test_car_modes.cpp test_loop_analysis.cpp)
list(APPEND VRTHS_INTEGRATION_TESTS test_car_plant.cpp test_car_vbi.cpp test_command_costs.cpp test_car_tables.cpp)
list(APPEND VRTHS_INTEGRATION_TESTS test_benchmark_engines.cpp)
list(APPEND VRTHS_UNIT_TESTS test_output_files.cpp)
list(APPEND VRTHS_CLI_TESTS test_readers.cpp test_car_cli.cpp test_car_study.cpp test_cli_assist.cpp)
list(APPEND VRTHS_CLI_TESTS test_promises.cpp)
list(APPEND VRTHS_CLI_TESTS test_input_conflicts.cpp)
list(APPEND VRTHS_UNIT_TESTS test_signal_names.cpp)
list(APPEND VRTHS_UNIT_TESTS test_step_metrics.cpp)
list(APPEND VRTHS_UNIT_TESTS test_reference_model.cpp)
list(APPEND VRTHS_UNIT_TESTS test_benchmark_plant.cpp)
list(APPEND VRTHS_CLI_TESTS test_summaries.cpp)
list(APPEND VRTHS_UNIT_TESTS test_seismic.cpp)
list(APPEND VRTHS_INTEGRATION_TESTS test_seismic_run.cpp)
list(APPEND VRTHS_CLI_TESTS test_benchmark_study.cpp)

file(GLOB VRTHS_TEST_FILES RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(f IN LISTS VRTHS_TEST_FILES)
  set(n 0)
  foreach(kind UNIT INTEGRATION CLI)
    if(f IN_LIST VRTHS_${kind}_TESTS)
      math(EXPR n "${n} + 1")
    endif()
  endforeach()
  if(NOT n EQUAL 1)
    message(FATAL_ERROR "tests/${f} must be in exactly one of VRTHS_UNIT_TESTS, VRTHS_INTEGRATION_TESTS, "
                        "VRTHS_CLI_TESTS in tests/CMakeLists.txt (it is in ${n})")
  endif()
endforeach()

# vrths_add_tests(NAME LABEL FILES... ) adds the executable of the listed files present.
function(vrths_add_tests name label)
  set(sources)
  foreach(f IN LISTS ARGN)
    if(f IN_LIST VRTHS_TEST_FILES)
      list(APPEND sources ${f})
    endif()
  endforeach()
  add_executable(${name} ${sources})
  target_link_libraries(${name} PRIVATE GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE VRTHS_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${label})
  # Under the sanitizers (build-sanitize, scripts/sanitize.sh) the test
  # programs' own code is compiled at -O1, the level AddressSanitizer is made
  # for: GCC compiles a GoogleTest file with ASan a fifth to two fifths faster
  # there than at -O2, and these files are about half of that build's time,
  # while vrths's libraries, whose code the tests exercise, stay at -O2. The
  # checks are the same (-O1 only inlines less, so the instrumentation sees
  # every access it saw at -O2).
  if(VRTHS_SANITIZE)
    target_compile_options(${name} PRIVATE -O1)
  endif()
endfunction()

# The binary, the example plug-in and the source tree, for the tests that run them.
function(vrths_tests_use_binary name)
  target_compile_definitions(${name} PRIVATE VRTHS_BINARY="$<TARGET_FILE:vrths>"
                                             VRTHS_PLUGIN="$<TARGET_FILE:vrths_plugin_extrapolation>"
                                             VRTHS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(${name} vrths vrths_plugin_extrapolation)
endfunction()

vrths_add_tests(vrths_unit_tests unit ${VRTHS_UNIT_TESTS})
target_link_libraries(vrths_unit_tests PRIVATE vrths_forces vrths_loop vrths_controllers vrths_bridge vrths_models)

vrths_add_tests(vrths_integration_tests integration ${VRTHS_INTEGRATION_TESTS})
target_link_libraries(vrths_integration_tests PRIVATE vrths_identify vrths_reports vrths_runs vrths_engines vrths_render
                      PkgConfig::MATIO)
vrths_tests_use_binary(vrths_integration_tests)

vrths_add_tests(vrths_cli_tests cli ${VRTHS_CLI_TESTS})
target_link_libraries(vrths_cli_tests PRIVATE vrths_apps)
vrths_tests_use_binary(vrths_cli_tests)

# A plug-in that crashes on purpose (segv, abort, throw) for test_survive.cpp:
# built with the tests only, never installed; its keys exist only when loaded.
add_library(vrths_test_plugin_crash MODULE plugins/crash/crash.cpp)
target_link_libraries(vrths_test_plugin_crash PRIVATE vrths::plugin)
target_compile_options(vrths_test_plugin_crash PRIVATE ${VRTHS_WARNINGS})
set_target_properties(vrths_test_plugin_crash PROPERTIES PREFIX "lib" OUTPUT_NAME "vrths_test_crash")
target_compile_definitions(vrths_cli_tests PRIVATE CRASH_PLUGIN="$<TARGET_FILE:vrths_test_plugin_crash>")
add_dependencies(vrths_cli_tests vrths_test_plugin_crash)
# A plug-in in plain C (plugins/abi/abi.c): the C ABI as this vrths speaks
# it, with abi_version + 1, and with a table too small, for the loader's
# refusals (test_controller_runs.cpp, PluginAbi.*).
enable_language(C)
foreach(variant IN ITEMS "" _next _small)
  add_library(vrths_test_plugin_abi${variant} MODULE plugins/abi/abi.c)
  target_link_libraries(vrths_test_plugin_abi${variant} PRIVATE vrths::plugin)
  target_compile_options(vrths_test_plugin_abi${variant} PRIVATE ${VRTHS_WARNINGS})
  set_target_properties(vrths_test_plugin_abi${variant} PROPERTIES PREFIX "lib" OUTPUT_NAME "vrths_test_abi${variant}"
                        C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  add_dependencies(vrths_cli_tests vrths_test_plugin_abi${variant})
endforeach()
target_compile_definitions(vrths_test_plugin_abi_next PRIVATE ABI_OFFSET=1)
target_compile_definitions(vrths_test_plugin_abi_small PRIVATE "TABLE_SIZE=offsetof(vrths_plugin, update)")
target_compile_definitions(vrths_cli_tests PRIVATE ABI_PLUGIN="$<TARGET_FILE:vrths_test_plugin_abi>"
                           ABI_NEXT_PLUGIN="$<TARGET_FILE:vrths_test_plugin_abi_next>"
                           ABI_SMALL_PLUGIN="$<TARGET_FILE:vrths_test_plugin_abi_small>")
# What the configure found (cmake/VrthsSimbody.cmake), for test_simbody_build.cpp.
set_source_files_properties(test_simbody_build.cpp PROPERTIES COMPILE_DEFINITIONS
  "VRTHS_TEST_SIMBODY_BUILD=\"${VRTHS_SIMBODY_BUILD}\";VRTHS_TEST_SIMBODY_NDEBUG=$<BOOL:${VRTHS_SIMBODY_NDEBUG}>;VRTHS_TEST_SIMBODY_VERSION=\"${VRTHS_SIMBODY_VERSION}\";VRTHS_TEST_SIMBODY_LIB_DIR=\"${Simbody_LIB_DIR}\";VRTHS_TEST_VERSION=\"${PROJECT_VERSION}\"")

# Install the build, then build the example plug-in and the run-API example
# out of the tree against it and run them with the installed binary.
add_test(NAME install.OutOfTreePluginAndProgram
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CXX_COMPILER})
set_tests_properties(install.OutOfTreePluginAndProgram PROPERTIES LABELS "integration;install" TIMEOUT 600)

# The configure's Simbody check (cmake/VrthsSimbody.cmake): flags that
# contradict the Simbody found stop a configure of a tiny project that
# includes the check, with a message naming the mismatch. Debian's binary
# with NDEBUG forced always; the fast Simbody without NDEBUG (a Debug build)
# when this build uses it.
function(vrths_add_mismatch_test name expect)
  add_test(NAME cmake.${name}
           COMMAND ${CMAKE_COMMAND} -DSOURCE=${PROJECT_SOURCE_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/${name}
                   "-DARGS=${ARGN}" "-DEXPECT=${expect}" -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/simbody_mismatch.cmake)
  set_tests_properties(cmake.${name} PROPERTIES LABELS cmake TIMEOUT 120)
endfunction()
vrths_add_mismatch_test(SimbodyMismatchDebianWithNdebug "built without NDEBUG, but the flags define NDEBUG"
                        -DVRTHS_SIMBODY_DIR=/usr -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS=-DNDEBUG)
if(VRTHS_SIMBODY_NDEBUG)
  vrths_add_mismatch_test(SimbodyMismatchFastWithoutNdebug "needs vrths built with NDEBUG"
                          -DVRTHS_SIMBODY_DIR=${Simbody_ROOT_DIR} -DCMAKE_BUILD_TYPE=Debug)
endif()

# The MATLAB/Octave toolbox (apps/matlab/) on real runs of the binary, with
# Octave from Debian (octave-cli, scripts/install-deps.sh): without it the
# test is there and fails saying so, so a machine that lacks it cannot pass
# for one that checked the toolbox. The toolbox is the one `vrths --version`
# names (build/share/vrths/matlab, a copy of apps/matlab).
find_program(VRTHS_OCTAVE octave-cli)
if(VRTHS_OCTAVE)
  add_test(NAME octave.Toolbox
           COMMAND ${VRTHS_OCTAVE} --no-gui --norc --quiet --eval
                   "addpath('${CMAKE_CURRENT_SOURCE_DIR}/octave'); test_toolbox('$<TARGET_FILE:vrths>', '${CMAKE_CURRENT_BINARY_DIR}/octave_runs')")
  add_test(NAME octave.Seismic
           COMMAND ${VRTHS_OCTAVE} --no-gui --norc --quiet --eval
                   "addpath('${CMAKE_CURRENT_SOURCE_DIR}/octave'); test_seismic_toolbox('$<TARGET_FILE:vrths>', '${CMAKE_CURRENT_BINARY_DIR}/octave_seismic')")
else()
  add_test(NAME octave.Toolbox COMMAND ${CMAKE_COMMAND} -E false)
  add_test(NAME octave.Seismic COMMAND ${CMAKE_COMMAND} -E false)
  message(WARNING "octave-cli not found (scripts/install-deps.sh installs it): the tests octave.* fail")
endif()
set_tests_properties(octave.Toolbox octave.Seismic PROPERTIES LABELS octave TIMEOUT 300)

# The fuzz harnesses replayed on their kept corpus and regressions (label
# fuzz); the fuzz build (-DVRTHS_FUZZ=ON) builds them as libFuzzer binaries.
if(NOT VRTHS_FUZZ)
  add_subdirectory(fuzz)
  # The replay harnesses are test programs too: -O1 under the sanitizers (above).
  if(VRTHS_SANITIZE)
    get_property(fuzz_targets DIRECTORY fuzz PROPERTY BUILDSYSTEM_TARGETS)
    foreach(t IN LISTS fuzz_targets)
      target_compile_options(${t} PRIVATE -O1)
    endforeach()
  endif()
endif()

# The Python module's pytest suite (scripts/test.sh runs it after the rest).
if(TARGET vrths_python)
  add_test(NAME python COMMAND ${Python3_EXECUTABLE} -m pytest -q ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python PROPERTIES LABELS python TIMEOUT 900
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;VRTHS_BUILD=${PROJECT_BINARY_DIR};VRTHS_BINARY=$<TARGET_FILE:vrths>;VRTHS_PLUGIN=$<TARGET_FILE:vrths_plugin_extrapolation>")
endif()
