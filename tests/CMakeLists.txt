# vrths tests: GoogleTest under CTest; physics checked against independent
# results (analytical solutions, the Eigen reference model, MODEL.md facts).
find_package(GTest REQUIRED)
file(GLOB VRTHS_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(vrths_tests ${VRTHS_TEST_SOURCES})
target_link_libraries(vrths_tests PRIVATE vrths_apps vrths_runs vrths_engines vrths_bridge vrths_render GTest::gtest GTest::gtest_main)
target_compile_definitions(vrths_tests PRIVATE VRTHS_BINARY="$<TARGET_FILE:vrths>"
                                               VRTHS_PLUGIN="$<TARGET_FILE:vrths_plugin_extrapolation>"
                                               VRTHS_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
                                               VRTHS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(vrths_tests vrths vrths_plugin_extrapolation)
include(GoogleTest)
gtest_discover_tests(vrths_tests DISCOVERY_TIMEOUT 60)

# The Python module's pytest suite (scripts/test.sh runs it after the rest).
if(TARGET vrths_python)
  add_test(NAME python COMMAND ${Python3_EXECUTABLE} -m pytest -q ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python PROPERTIES LABELS python TIMEOUT 900
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;VRTHS_BUILD=${PROJECT_BINARY_DIR};VRTHS_BINARY=$<TARGET_FILE:vrths>;VRTHS_PLUGIN=$<TARGET_FILE:vrths_plugin_extrapolation>")
endif()
