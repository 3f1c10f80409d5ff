# Frame-file input/output shared by the CLI, the benchmarks and the tests.
add_library(dynapack_io STATIC
  io/frame_files.cc
  io/obj_io.cc
  io/error_metrics.cc
)
target_include_directories(dynapack_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/io)
target_link_libraries(dynapack_io PUBLIC dynapack::core)
if(DYNAPACK_VTK_IO_SOURCES)
  # Every mesh format VTK reads (vtp, vtu, ply, stl, pvd), when built with VTK.
  target_sources(dynapack_io PRIVATE ${DYNAPACK_VTK_IO_SOURCES})
  target_compile_definitions(dynapack_io PUBLIC DYNAPACK_HAVE_VTK_IO=1)
  target_link_libraries(dynapack_io PRIVATE ${DYNAPACK_VTK_IO_LIBRARIES})
endif()

# A generated animation of any size (dynapack synth, the benchmarks, tests).
add_library(dynapack_synthetic STATIC synthetic_surface.cc)
target_include_directories(dynapack_synthetic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dynapack_synthetic PUBLIC dynapack::core)

# CLI11 (header-only, Debian's libcli11-dev) parses the tools' arguments;
# the Core does without it.
find_package(CLI11 CONFIG REQUIRED)

add_executable(dynapack dynapack_cli.cc progress.cc)
target_link_libraries(dynapack PRIVATE dynapack_io dynapack_synthetic CLI11::CLI11)
install(TARGETS dynapack RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The paper's chicken table, ours beside the paper's.
add_executable(dynapack-paper paper_table.cc)
target_link_libraries(dynapack-paper PRIVATE dynapack_io CLI11::CLI11)

# Core codec speed (encode and decode million vertices per second).
add_executable(dynapack-speed speed_bench.cc)
target_link_libraries(dynapack-speed PRIVATE dynapack_io CLI11::CLI11)

# Decoding speed of .dpk files, positions and arrays (Tools/bench/array_cost.sh).
add_executable(dynapack-decode-speed decode_speed.cc)
target_link_libraries(dynapack-decode-speed PRIVATE dynapack_io CLI11::CLI11)

if(DYNAPACK_BUILD_TESTS)
  # The CLI's --help per command, CLI11's errors, progress in a log and on a
  # terminal.
  add_test(NAME cli_usage
    COMMAND ${CMAKE_COMMAND} -DDYNAPACK=$<TARGET_FILE:dynapack>
            -DSAMPLE=${PROJECT_SOURCE_DIR}/Data/chicken-40.tar.xz
            -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_usage
            -P ${PROJECT_SOURCE_DIR}/Testing/Core/cli_usage_test.cmake)
  # dynapack-speed and dynapack-paper leave no unpacked frames behind.
  set(_chicken "${DYNAPACK_EXTERNAL_DATA_DIR}/chicken-crossing-obj.tar.xz")
  if(EXISTS "${_chicken}")
    add_test(NAME tools_leave_no_scratch
      COMMAND ${CMAKE_COMMAND} -DSPEED=$<TARGET_FILE:dynapack-speed>
              -DPAPER=$<TARGET_FILE:dynapack-paper> -DCHICKEN=${_chicken}
              -DWORK=${CMAKE_CURRENT_BINARY_DIR}/tools_scratch
              -P ${PROJECT_SOURCE_DIR}/Testing/Core/cli_scratch_test.cmake)
    set_tests_properties(tools_leave_no_scratch PROPERTIES TIMEOUT 300)
  endif()
endif()

if(DYNAPACK_BUILD_BENCH AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()

# The C++ decoder's integers as JSON (public API only), for
# Testing/Python/test_reference_decoder.py to compare with the decoder
# written from docs/FORMAT.md alone.
add_executable(dynapack-dump-integers dump_integers.cc)
target_link_libraries(dynapack-dump-integers PRIVATE dynapack::core)
