# vrths_loop: what happens at a sample instant, the same for every engine:
# sensors and their noise, fault injection, the limit detectors (interlocks),
# stop requests (SIGINT/SIGTERM), the controller call and the recorded row.
# Plain C++: nothing here includes Simbody.
add_library(vrths_loop STATIC SampledLoop.cpp Faults.cpp Interlock.cpp Interrupt.cpp)
target_link_libraries(vrths_loop PUBLIC vrths_controllers vrths_models)
target_compile_options(vrths_loop PRIVATE ${VRTHS_WARNINGS})

# vrths_loop_simbody: the one adapter that runs the sampled loop as a Simbody
# periodic event handler.
add_library(vrths_loop_simbody STATIC SimbodySampledLoopHandler.cpp)
target_link_libraries(vrths_loop_simbody PUBLIC vrths_loop vrths_simbody)
target_compile_options(vrths_loop_simbody PRIVATE ${VRTHS_WARNINGS})
