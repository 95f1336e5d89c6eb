# vrths_forces: custom Simbody force elements: the Eq. 13 hydraulic actuator
# (owns the load-pressure state), the RTHS benchmark's actuator (owns its
# valve's and force's states), a specimen's suspensions and the bridge
# coupling force (every .cpp here is one of the globbed sources).
file(GLOB VRTHS_FORCES_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(vrths_forces STATIC ${VRTHS_FORCES_SOURCES})
target_include_directories(vrths_forces PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(vrths_forces PUBLIC vrths_bridge vrths_simbody)
target_compile_options(vrths_forces PRIVATE ${VRTHS_WARNINGS})
