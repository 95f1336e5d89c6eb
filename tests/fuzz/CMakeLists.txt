# The fuzz harnesses of the readers of outside input (tests/fuzz/README.md).
# Each fuzz_NAME.cpp defines LLVMFuzzerTestOneInput and links the libraries
# of its reader.
#   -DVRTHS_FUZZ=ON (clang, a build tree of its own: scripts/fuzz.sh):
#       fuzz_NAME, a libFuzzer binary; the whole tree is compiled with
#       -fsanitize=fuzzer-no-link,address,undefined (top CMakeLists.txt).
#   otherwise (the normal build, any compiler): fuzz_NAME_replay, the
#       harness with replay_main.cpp, and the CTest test fuzz.NAME (label
#       fuzz) feeding it every kept input of corpus/NAME and regressions/NAME.
set(VRTHS_FUZZ_HARNESSES ini json study run_recording recording track_profile plugin link openfresco link_session seismic)
set(VRTHS_FUZZ_LIBS_ini vrths_runs)
set(VRTHS_FUZZ_LIBS_json vrths_runs vrths_models)
set(VRTHS_FUZZ_LIBS_study vrths_runs)
set(VRTHS_FUZZ_LIBS_run_recording vrths_render vrths_models)
set(VRTHS_FUZZ_LIBS_recording vrths_identify)
set(VRTHS_FUZZ_LIBS_track_profile vrths_bridge vrths_models)
set(VRTHS_FUZZ_LIBS_seismic vrths_bridge vrths_models)
set(VRTHS_FUZZ_LIBS_plugin vrths_controllers vrths_models)
set(VRTHS_FUZZ_LIBS_link vrths_link)
set(VRTHS_FUZZ_LIBS_openfresco vrths_link)
set(VRTHS_FUZZ_LIBS_link_session vrths_link)

foreach(name IN LISTS VRTHS_FUZZ_HARNESSES)
  if(VRTHS_FUZZ)
    add_executable(fuzz_${name} fuzz_${name}.cpp)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    set(target fuzz_${name})
  else()
    add_executable(fuzz_${name}_replay fuzz_${name}.cpp replay_main.cpp)
    set(target fuzz_${name}_replay)
    set(inputs ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
      list(APPEND inputs ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
    endif()
    add_test(NAME fuzz.${name} COMMAND ${target} ${inputs})
    set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz TIMEOUT 300)
  endif()
  target_link_libraries(${target} PRIVATE ${VRTHS_FUZZ_LIBS_${name}})
  target_compile_options(${target} PRIVATE ${VRTHS_WARNINGS})
endforeach()
