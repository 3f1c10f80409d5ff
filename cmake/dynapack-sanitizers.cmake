# Sanitizer and fuzzer instrumentation for every target of the build.
#   DYNAPACK_SANITIZERS     e.g. "address,undefined": each target compiled
#                           and linked with -fsanitize=..., and any finding
#                           ends the program (no recovery), so a test fails.
#   DYNAPACK_BUILD_FUZZERS  also instruments every target for coverage
#                           (-fsanitize=fuzzer-no-link) and builds the
#                           libFuzzer targets of Testing/Fuzz; clang only, and
#                           address,undefined unless sanitizers are named.
# Target options such as Core's -ffp-contract=off stay as they are.
if(DYNAPACK_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "DYNAPACK_BUILD_FUZZERS needs clang (libFuzzer), not ${CMAKE_CXX_COMPILER_ID}: "
                        "configure with CC=clang CXX=clang++")
  endif()
  if(NOT DYNAPACK_SANITIZERS)
    set(DYNAPACK_SANITIZERS address,undefined)
  endif()
endif()

if(DYNAPACK_SANITIZERS)
  message(STATUS "Dynapack: -fsanitize=${DYNAPACK_SANITIZERS}")
  # Frame pointers give whole stacks in the reports at little cost.
  add_compile_options(-fsanitize=${DYNAPACK_SANITIZERS} -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${DYNAPACK_SANITIZERS})
endif()

if(DYNAPACK_BUILD_FUZZERS)
  # Coverage feedback from the library code too, not only the fuzz targets;
  # test programs linked without libFuzzer run with the sanitizers' stubs.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
