# vrths_link: what runs a case against the outside world: the wall-clock
# pacer of the sampled loop (realtime = on), the network link between the
# transfer system (`vrths serve`) and the numerical substructure (`vrths vbi
# --link`) as a transport under the loop's boundary (a ReferenceSource on the
# table's side), and the OpenFresco server as one protocol of it. POSIX
# clocks and sockets; no printing.
add_library(vrths_link STATIC LinkParams.cpp DurationHistogram.cpp Pacer.cpp Socket.cpp LinkProtocol.cpp LinkSession.cpp
            LinkChannel.cpp RestRamp.cpp TableLink.cpp SubstructureLink.cpp OpenFresco.cpp)
target_link_libraries(vrths_link PUBLIC vrths_loop vrths_models)
# Boost.Histogram is header-only and stays inside the .cpp files (no exported dependency).
target_include_directories(vrths_link SYSTEM PRIVATE ${Boost_INCLUDE_DIRS})
target_compile_options(vrths_link PRIVATE ${VRTHS_WARNINGS})
