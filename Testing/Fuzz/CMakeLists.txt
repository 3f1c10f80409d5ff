# Fuzz targets (README.md here). Each <name>_fuzzer.cc defines
# LLVMFuzzerTestOneInput. With DYNAPACK_BUILD_FUZZERS (clang) each becomes
# the libFuzzer program dynapack_fuzz_<name>; with the tests each is also
# linked to replay_main.cc as dynapack_replay_<name>, and ctest replays
# its seeds and the findings kept in regressions/<name>/ on it.
set(DYNAPACK_FUZZ_TARGETS decoder cells array_chunks obj roundtrip)

# What the targets share: the file surgery, the codec's internal headers
# (a fuzz target may call them) and the OBJ reader.
add_library(dynapack_fuzz_support STATIC chunk_file.cc chunk_mutator.cc)
target_include_directories(dynapack_fuzz_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/Core/src)
target_link_libraries(dynapack_fuzz_support PUBLIC dynapack_io)
# The checks recompute the decoder's arithmetic: the same rounding as Core.
target_compile_options(dynapack_fuzz_support PUBLIC $<$<CXX_COMPILER_ID:GNU,Clang>:-ffp-contract=off -Wall -Wextra>)

# The seed corpora, made from the golden files.
add_executable(dynapack_fuzz_seeds make_seeds.cc)
target_link_libraries(dynapack_fuzz_seeds PRIVATE dynapack_fuzz_support)
target_compile_definitions(dynapack_fuzz_seeds PRIVATE DYNAPACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set(seeds ${CMAKE_CURRENT_BINARY_DIR}/seeds)

if(DYNAPACK_BUILD_FUZZERS)
  foreach(name IN LISTS DYNAPACK_FUZZ_TARGETS)
    add_executable(dynapack_fuzz_${name} ${name}_fuzzer.cc)
    target_link_libraries(dynapack_fuzz_${name} PRIVATE dynapack_fuzz_support)
    target_link_options(dynapack_fuzz_${name} PRIVATE -fsanitize=fuzzer)
  endforeach()
  # The decoder's chunk-aware mutator; dynapack_fuzz_decoder_plain keeps
  # libFuzzer's own mutations, to measure what the mutator adds.
  target_sources(dynapack_fuzz_decoder PRIVATE decoder_mutator.cc)
  add_executable(dynapack_fuzz_decoder_plain decoder_fuzzer.cc)
  target_link_libraries(dynapack_fuzz_decoder_plain PRIVATE dynapack_fuzz_support)
  target_link_options(dynapack_fuzz_decoder_plain PRIVATE -fsanitize=fuzzer)
endif()

if(DYNAPACK_BUILD_TESTS)
  add_test(NAME fuzz_seeds COMMAND dynapack_fuzz_seeds ${seeds})
  set_tests_properties(fuzz_seeds PROPERTIES FIXTURES_SETUP fuzz_seeds)
  foreach(name IN LISTS DYNAPACK_FUZZ_TARGETS)
    add_executable(dynapack_replay_${name} ${name}_fuzzer.cc replay_main.cc)
    target_link_libraries(dynapack_replay_${name} PRIVATE dynapack_fuzz_support)
    # Every target has its folder of regressions, empty (but for a
    # .gitkeep) while nothing was found: a missing one fails the replay.
    add_test(NAME fuzz_replay_${name}
             COMMAND dynapack_replay_${name} ${seeds}/${name} ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
    set_tests_properties(fuzz_replay_${name} PROPERTIES FIXTURES_REQUIRED fuzz_seeds)
  endforeach()

  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_executable(dynapack_fuzz_tests chunk_mutator_test.cc)
  target_link_libraries(dynapack_fuzz_tests PRIVATE dynapack_fuzz_support GTest::gtest_main)
  target_compile_definitions(dynapack_fuzz_tests PRIVATE DYNAPACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(dynapack_fuzz_tests DISCOVERY_TIMEOUT 60)
endif()
