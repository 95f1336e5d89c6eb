# vrths_bridge: the numerical substructure's math (modal bridge of simply supported
# spans and its integrators, track irregularity, the substructure, the standard model). Plain C++/Eigen:
# nothing here includes Simbody.
file(GLOB VRTHS_BRIDGE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(vrths_bridge STATIC ${VRTHS_BRIDGE_SOURCES})
target_include_directories(vrths_bridge PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(vrths_bridge PUBLIC vrths_models Eigen3::Eigen)
target_compile_options(vrths_bridge PRIVATE ${VRTHS_WARNINGS})
