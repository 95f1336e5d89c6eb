# vrths_python: the Python module `vrths` (pybind11) over the run API
# (apps/runs), the reports (apps/reports) and the identification
# (apps/identify): configurations, runs with NumPy results, controllers and
# reference sources written in Python. Built into build/python/ when
# pybind11 and the Python headers are found; docs/PYTHON.md describes it.

# Debian's python3-numpy, python3-pytest and python3-matplotlib belong to the
# system interpreter; a pyenv or conda python3 earlier on PATH does not see
# them. -DPython3_EXECUTABLE=... picks another one.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "the Python interpreter the vrths module is built for")
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module NumPy)
if(Python3_FOUND)
  find_package(pybind11 CONFIG)
endif()
if(NOT (Python3_FOUND AND pybind11_FOUND))
  message(STATUS "pybind11 or Python 3 (with NumPy) not found: the Python module vrths is not built")
  return()
endif()

# NO_EXTRAS: no LTO and no stripping (the static libraries below are not LTO
# objects, and symbols help a debugger). Neither pybind11 nor FindPython adds
# -DNDEBUG (python3-config --cflags would); the top CMakeLists defines it
# only as the Simbody found was built (cmake/VrthsSimbody.cmake).
# One binding file per area (Module.h), registered from vrths_module.cpp.
pybind11_add_module(vrths_python MODULE NO_EXTRAS vrths_module.cpp ConfigBindings.cpp StopRequests.cpp
                    PythonHooks.cpp ResultBindings.cpp RunBindings.cpp SweepBindings.cpp ControllerBindings.cpp
                    LabBindings.cpp ReportBindings.cpp)
target_link_libraries(vrths_python PRIVATE vrths_reports vrths_identify vrths_runs)
target_compile_options(vrths_python PRIVATE ${VRTHS_WARNINGS})
set_target_properties(vrths_python PROPERTIES OUTPUT_NAME vrths LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)
# Controller plug-ins (vrths.load_plugin) resolve the registry's and the
# Config's symbols from the module, as they do from the vrths binary.
target_link_options(vrths_python PRIVATE -Wl,--whole-archive $<TARGET_FILE:vrths_controllers>
                    $<TARGET_FILE:vrths_models> -Wl,--no-whole-archive)

# `cmake --install build` puts the module in Debian's directory of packaged
# Python modules under the prefix, lib/python3/dist-packages (/usr in the
# .deb: found by Debian's python3; under another prefix it needs PYTHONPATH,
# docs/PYTHON.md).
set(VRTHS_PYTHON_PACKAGE_DIR lib/python3/dist-packages CACHE STRING
    "where `cmake --install` puts the Python module vrths (relative: under the prefix)")
install(TARGETS vrths_python LIBRARY DESTINATION ${VRTHS_PYTHON_PACKAGE_DIR})
# The interpreter's own site directory (on Debian /usr/local/lib/python3.X/
# dist-packages, which /usr/bin/python3 searches): `cmake --install build
# --component python` (scripts/setup.sh) makes `import vrths` work anywhere
# without a package.
if(NOT DEFINED VRTHS_PYTHON_INSTALL_DIR)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import site; print(site.getsitepackages()[0])"
                  OUTPUT_VARIABLE site_dir OUTPUT_STRIP_TRAILING_WHITESPACE)
  set(VRTHS_PYTHON_INSTALL_DIR "${site_dir}" CACHE PATH "where `cmake --install --component python` puts vrths")
endif()
install(TARGETS vrths_python LIBRARY DESTINATION ${VRTHS_PYTHON_INSTALL_DIR} COMPONENT python EXCLUDE_FROM_ALL)
# What the .deb needs for the module: the Python X.Y it was built for, NumPy.
math(EXPR vrths_next_minor "${Python3_VERSION_MINOR} + 1")
set(VRTHS_PYTHON_DEB_DEPENDS
    "python3 (>= ${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}~), python3 (<< ${Python3_VERSION_MAJOR}.${vrths_next_minor}), python3-numpy"
    CACHE INTERNAL "the .deb's dependencies of the Python module")
