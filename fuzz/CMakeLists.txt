# Fuzz targets for the three input readers, one source per target, each
# defining LLVMFuzzerTestOneInput (README, `make fuzz`):
#   scenario    the TOML scenario loader and --set overrides (fjord_config)
#   liggghts    the LIGGGHTS data-file importer (fjord_melange)
#   state_file  the HDF5 state-file reader (fjord_io)
#   checkpoint  the checkpoint reader behind its checksum (fjord_io)
# Their corpora are corpus/<target>/, dictionaries <target>.dict.
set(FJORD_FUZZ_TARGETS scenario liggghts state_file checkpoint)
set(FJORD_FUZZ_LIBRARY_scenario fjord_config)
set(FJORD_FUZZ_LIBRARY_liggghts fjord_melange)
set(FJORD_FUZZ_LIBRARY_state_file fjord_io)
set(FJORD_FUZZ_LIBRARY_checkpoint fjord_io)

foreach(target IN LISTS FJORD_FUZZ_TARGETS)
  # Every build: the target's source on a plain main that replays its corpus,
  # a ctest test that takes seconds and needs no clang.
  add_executable(fjord_fuzz_replay_${target} fuzz_${target}.cpp replay_main.cpp)
  target_link_libraries(fjord_fuzz_replay_${target} PRIVATE ${FJORD_FUZZ_LIBRARY_${target}})
  target_include_directories(fjord_fuzz_replay_${target} PRIVATE ${CMAKE_SOURCE_DIR})
  add_test(NAME fuzz_corpus_replay_${target}
           COMMAND fjord_fuzz_replay_${target} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target})
  set_tests_properties(fuzz_corpus_replay_${target} PROPERTIES TIMEOUT 120 LABELS fuzz)
  # Under make test-sanitize, the state files' settings of make fuzz
  # (run_fuzzers.sh says why): HDF5's known leaks, and malloc returning null
  # for the petabytes a damaged object header claims, as in a normal build.
  # The same for checkpoints, HDF5 files read through the same calls.
  if(target STREQUAL "state_file" OR target STREQUAL "checkpoint")
    set_tests_properties(fuzz_corpus_replay_${target} PROPERTIES ENVIRONMENT
      "ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:allocator_may_return_null=1;LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/${target}.lsan.supp:print_suppressions=0:fast_unwind_on_malloc=0")
  endif()

  # FJORD_FUZZ (make fuzz): the libFuzzer program; the libraries it links are
  # instrumented by the options the root CMakeLists.txt sets.
  if(FJORD_FUZZ)
    add_executable(fuzz_${target} fuzz_${target}.cpp)
    target_link_libraries(fuzz_${target} PRIVATE ${FJORD_FUZZ_LIBRARY_${target}})
    target_include_directories(fuzz_${target} PRIVATE ${CMAKE_SOURCE_DIR})
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
    set_target_properties(fuzz_${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
  endif()
endforeach()
