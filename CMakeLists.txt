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

# Debian's Simbody 3.7 was built without NDEBUG and StateImpl.h changes its
# layout under NDEBUG: code built with -DNDEBUG crashes in realizeTopology().
# Optimize, but never define NDEBUG.
foreach(cfg RELEASE RELWITHDEBINFO MINSIZEREL)
  string(REPLACE "-DNDEBUG" "" CMAKE_CXX_FLAGS_${cfg} "${CMAKE_CXX_FLAGS_${cfg}}")
endforeach()
set(CMAKE_CXX_FLAGS_RELEASE "-O2")

find_package(Simbody REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost REQUIRED COMPONENTS program_options)
find_package(nlohmann_json 3 REQUIRED)
# MPI (Open MPI from Debian, scripts/install-deps.sh) spreads `vrths sweep`
# over ranks; without it the sweep runs on the local cores only.
find_package(MPI COMPONENTS CXX)
if(NOT MPI_CXX_FOUND)
  message(WARNING "MPI not found: vrths sweep will run on the local cores only")
endif()

# Project warnings (Simbody's headers are included as SYSTEM, so quiet).
set(VRTHS_WARNINGS -Wall -Wextra -Wno-unused-parameter)

add_library(vrths_simbody INTERFACE)
target_include_directories(vrths_simbody SYSTEM INTERFACE ${Simbody_INCLUDE_DIR})
target_link_libraries(vrths_simbody INTERFACE ${Simbody_LIBRARIES})
target_link_directories(vrths_simbody INTERFACE ${Simbody_LIB_DIR})

add_subdirectory(models)
add_subdirectory(bridge)
add_subdirectory(controllers)
add_subdirectory(forces)
add_subdirectory(render)
add_subdirectory(apps)

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
