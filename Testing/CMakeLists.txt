find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(dynapack_core_tests
  Core/test_meshes.cc
  Core/field_case.cc
  Core/pieces_test.cc
  Core/corner_table_test.cc
  Core/edgebreaker_test.cc
  Core/predictor_test.cc
  Core/replica_rule_test.cc
  Core/rate_caps_test.cc
  Core/still_blocks_test.cc
  Core/compact_frames_test.cc
  Core/velocity_rule_test.cc
  Core/trend_rule_test.cc
  Core/value_table_test.cc
  Core/lean_frames_test.cc
  Core/kinematic_rule_test.cc
  Core/range_coder_test.cc
  Core/rans_coder_test.cc
  Core/codec_roundtrip_test.cc
  Core/container_test.cc
  Core/damage_test.cc
  Core/golden_test.cc
  Core/reference_frames_test.cc
  Core/attributes_test.cc
  Core/frame_parts_test.cc
  Core/obj_io_test.cc
  Core/synthetic_surface_test.cc
)
target_include_directories(dynapack_core_tests PRIVATE
  ${PROJECT_SOURCE_DIR}/Core/src ${CMAKE_CURRENT_SOURCE_DIR}/Core ${PROJECT_SOURCE_DIR}/Tools
  ${CMAKE_CURRENT_SOURCE_DIR}/Fuzz)
# dynapack_fuzz_support (Fuzz/): files edited behind their CRCs.
target_link_libraries(dynapack_core_tests PRIVATE dynapack_io dynapack_synthetic dynapack_fuzz_support
                      GTest::gtest_main)
target_compile_definitions(dynapack_core_tests PRIVATE
  DYNAPACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  DYNAPACK_SHARED_DATA_DIR="${DYNAPACK_EXTERNAL_DATA_DIR}")
gtest_discover_tests(dynapack_core_tests DISCOVERY_TIMEOUT 60
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})

# The CLI end to end on the bundled sample.
add_test(NAME cli_bundled_sample
  COMMAND ${CMAKE_COMMAND} -DDYNAPACK=$<TARGET_FILE:dynapack>
          -DSAMPLE=${PROJECT_SOURCE_DIR}/Data/chicken-40.tar.xz
          -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_sample
          -P ${CMAKE_CURRENT_SOURCE_DIR}/Core/cli_test.cmake)

# The CLI on finished files that are damaged: errors, --salvage, --verify.
add_test(NAME cli_damaged_files
  COMMAND ${CMAKE_COMMAND} -DDYNAPACK=$<TARGET_FILE:dynapack>
          -DDATA=${CMAKE_CURRENT_SOURCE_DIR}/Data
          -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_damaged
          -P ${CMAKE_CURRENT_SOURCE_DIR}/Core/cli_damage_test.cmake)

# The CLI on inputs it must refuse naming file and line, its messages for
# steps and NaNs, and the temporary files a killed encode leaves.
add_test(NAME cli_bad_input
  COMMAND ${CMAKE_COMMAND} -DDYNAPACK=$<TARGET_FILE:dynapack>
          -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_bad_input
          -P ${CMAKE_CURRENT_SOURCE_DIR}/Core/cli_input_test.cmake)

# The CLI for scale: pieces, threads, decode --format null, synth.
add_test(NAME cli_pieces_and_synth
  COMMAND ${CMAKE_COMMAND} -DDYNAPACK=$<TARGET_FILE:dynapack>
          -DSAMPLE=${PROJECT_SOURCE_DIR}/Data/chicken-40.tar.xz -DDATA=${CMAKE_CURRENT_SOURCE_DIR}/Data
          -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_pieces
          -P ${CMAKE_CURRENT_SOURCE_DIR}/Core/cli_pieces_test.cmake)

# The decoder written from docs/FORMAT.md alone (Testing/Python) against the
# C++ decoder, on the golden files and on looped clips the CLI encodes here.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME reference_decoder_python
    COMMAND "${Python3_EXECUTABLE}" "${PROJECT_SOURCE_DIR}/Testing/Python/test_reference_decoder.py"
            --dump-tool "$<TARGET_FILE:dynapack-dump-integers>"
            --dynapack "$<TARGET_FILE:dynapack>"
            --data "${PROJECT_SOURCE_DIR}/Testing/Data"
            --work "${CMAKE_CURRENT_BINARY_DIR}/reference_decoder")
  set_tests_properties(reference_decoder_python PROPERTIES TIMEOUT 120)
endif()

# The installed library, headers, CLI and CMake package, used by a project
# outside the tree (find_package and pkg-config). Not from a sanitizer
# build: its library needs the sanitizers' runtimes, which no user links.
if(NOT DYNAPACK_SANITIZERS AND NOT DYNAPACK_BUILD_FUZZERS)
  set(_install_test_vtk)
  if(DYNAPACK_WITH_VTK AND NOT DYNAPACK_WITH_PARAVIEW)
    set(_install_test_vtk -DVTK_DIR=${VTK_DIR})
  endif()
  add_test(NAME install_and_use_downstream
    COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -DSOURCE=${PROJECT_SOURCE_DIR}
            -DWORK=${CMAKE_CURRENT_BINARY_DIR}/install_test -DPARAVIEW=${DYNAPACK_WITH_PARAVIEW}
            ${_install_test_vtk}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/Install/install_test.cmake)
  set_tests_properties(install_and_use_downstream PROPERTIES TIMEOUT 600)
endif()
