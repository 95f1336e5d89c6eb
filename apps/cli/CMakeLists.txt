# vrths_apps: the command-line front end (Boost.Program_options): parses
# options, calls the run API (apps/runs), prints and returns exit statuses.
add_library(vrths_apps STATIC Cli.cpp Commands.cpp Runs.cpp RunSupport.cpp Bench.cpp Sweep.cpp RenderCommands.cpp LinkCommands.cpp
            Identify.cpp Process.cpp Modes.cpp Manual.cpp Seismic.cpp)
target_link_libraries(vrths_apps PUBLIC vrths_reports vrths_runs vrths_render vrths_identify Boost::program_options)
target_compile_options(vrths_apps PRIVATE ${VRTHS_WARNINGS})
set_source_files_properties(Cli.cpp Manual.cpp PROPERTIES COMPILE_DEFINITIONS VRTHS_VERSION="${PROJECT_VERSION}")
# Open MPI for `vrths sweep` under mpirun (MPI_Init only then, Sweep.h).
if(MPI_CXX_FOUND)
  target_link_libraries(vrths_apps PUBLIC MPI::MPI_CXX)
  target_compile_definitions(vrths_apps PRIVATE VRTHS_HAVE_MPI=1)
endif()

add_executable(vrths main.cpp)
target_link_libraries(vrths PRIVATE vrths_apps)
target_compile_options(vrths PRIVATE ${VRTHS_WARNINGS})
# The binary exports the whole of vrths_controllers and vrths_models (a
# plug-in of the C ABI needs none of them: controllers/plugin/vrths_plugin.h).
# The binary stays at build/apps/vrths, where the scripts and docs name it.
set_target_properties(vrths PROPERTIES ENABLE_EXPORTS ON RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/apps)
target_link_options(vrths PRIVATE -Wl,--whole-archive $<TARGET_FILE:vrths_controllers> $<TARGET_FILE:vrths_models> -Wl,--no-whole-archive)

# The bash completion script and the man page, generated from the command
# table by the binary itself (Manual.h), for `cmake --install` and the .deb.
include(GNUInstallDirs)
set(VRTHS_GENERATED_DIR ${PROJECT_BINARY_DIR}/share)
add_custom_command(OUTPUT ${VRTHS_GENERATED_DIR}/bash-completion/completions/vrths ${VRTHS_GENERATED_DIR}/man/man1/vrths.1
                   COMMAND ${CMAKE_COMMAND} -E make_directory ${VRTHS_GENERATED_DIR}/bash-completion/completions
                           ${VRTHS_GENERATED_DIR}/man/man1
                   COMMAND vrths completion > ${VRTHS_GENERATED_DIR}/bash-completion/completions/vrths
                   COMMAND vrths man > ${VRTHS_GENERATED_DIR}/man/man1/vrths.1
                   DEPENDS vrths COMMENT "vrths completion, vrths man")
add_custom_target(vrths_manual ALL DEPENDS ${VRTHS_GENERATED_DIR}/bash-completion/completions/vrths
                                           ${VRTHS_GENERATED_DIR}/man/man1/vrths.1)
install(FILES ${VRTHS_GENERATED_DIR}/bash-completion/completions/vrths
        DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions)
install(FILES ${VRTHS_GENERATED_DIR}/man/man1/vrths.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
# The binary is built (and linked once) before the target that runs it:
# without the target-level order a parallel make links it again here.
add_dependencies(vrths_manual vrths)
