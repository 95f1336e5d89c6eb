# A program of your own on the vrths run API, built against an installed
# vrths (cmake --install build --prefix P):
#   cmake -S docs/examples/run_api -B build-run-api -DCMAKE_PREFIX_PATH=P
#   cmake --build build-run-api && build-run-api/vrths_run_api
cmake_minimum_required(VERSION 3.16)
project(vrths_run_api_example LANGUAGES CXX)
find_package(vrths 0.1 REQUIRED)

add_executable(vrths_run_api main.cpp)
target_link_libraries(vrths_run_api PRIVATE vrths::runs)
