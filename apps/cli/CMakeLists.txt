# vrths_apps: the CLI (Boost.Program_options) and the run commands; the vrths
# binary only wires the libraries together.
add_library(vrths_apps STATIC Cli.cpp Runs.cpp Bench.cpp Sweep.cpp RenderCommands.cpp)
target_link_libraries(vrths_apps PUBLIC vrths_engines vrths_loop vrths_controllers vrths_bridge vrths_render Boost::program_options)
target_compile_options(vrths_apps PRIVATE ${VRTHS_WARNINGS})
# Open MPI for `vrths sweep` under mpirun (MPI_Init only then, Sweep.h).
if(MPI_CXX_FOUND)
  target_link_libraries(vrths_apps PUBLIC MPI::MPI_CXX)
  target_compile_definitions(vrths_apps PRIVATE VRTHS_HAVE_MPI=1)
endif()

add_executable(vrths main.cpp)
target_link_libraries(vrths PRIVATE vrths_apps)
target_compile_options(vrths PRIVATE ${VRTHS_WARNINGS})
# Plug-ins resolve the registry's symbols from the binary.
set_target_properties(vrths PROPERTIES ENABLE_EXPORTS ON)
target_link_options(vrths PRIVATE -Wl,--whole-archive $<TARGET_FILE:vrths_controllers> $<TARGET_FILE:vrths_models> -Wl,--no-whole-archive)
# Shared run plumbing and the robustness study (issue 7).
target_sources(vrths_apps PRIVATE RunSupport.cpp Robustness.cpp)
