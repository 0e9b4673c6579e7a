# libFuzzer targets, one per front door (SA_FUZZ=ON, clang; scripts/fuzz.sh builds and runs
# them). The libraries are built with -fsanitize=fuzzer-no-link (top CMakeLists.txt) so the
# fuzzer sees their coverage; each target links libFuzzer's main.
set(SA_FUZZ_TARGETS bvh config manifest states transcript signals safetensors llm_reply
                    retry_after)
set(SA_FUZZ_LIBS_bvh sa_data)
set(SA_FUZZ_LIBS_config sa_core)
set(SA_FUZZ_LIBS_manifest sa_data)
set(SA_FUZZ_LIBS_states sa_data)
set(SA_FUZZ_LIBS_transcript sa_agent)
set(SA_FUZZ_LIBS_signals sa_scene)
set(SA_FUZZ_LIBS_safetensors sa_data)
set(SA_FUZZ_LIBS_llm_reply sa_agent)
set(SA_FUZZ_LIBS_retry_after sa_agent)
foreach(t ${SA_FUZZ_TARGETS})
  add_executable(${t}_fuzz ${t}_fuzz.cpp)
  target_link_libraries(${t}_fuzz PRIVATE ${SA_FUZZ_LIBS_${t}})
  target_include_directories(${t}_fuzz PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${t}_fuzz PRIVATE SA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_options(${t}_fuzz PRIVATE -fsanitize=fuzzer)
endforeach()
list(TRANSFORM SA_FUZZ_TARGETS APPEND _fuzz OUTPUT_VARIABLE SA_FUZZ_EXES)
add_custom_target(fuzzers DEPENDS ${SA_FUZZ_EXES})
