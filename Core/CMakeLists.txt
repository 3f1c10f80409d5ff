# The codec: C++17 and the standard library, nothing else.
add_library(dynapack_core
  src/status.cc
  src/sinks.cc
  src/crc32.cc
  src/quantizer.cc
  src/corner_table.cc
  src/edgebreaker.cc
  src/traversal.cc
  src/range_coder.cc
  src/rans_coder.cc
  src/residual_coder.cc
  src/container.cc
  src/connectivity_codec.cc
  src/frame_codec.cc
  src/value_mapping.cc
  src/value_table.cc
  src/attribute_codec.cc
  src/velocity_rule.cc
  src/cell_structure.cc
  src/cell_order.cc
  src/array_chunks.cc
  src/partition.cc
  src/pieces.cc
  src/pieced_writer.cc
  src/pieced_decoder.cc
  src/thread_pool.cc
  src/encoder.cc
  src/decoder.cc
)
add_library(dynapack::core ALIAS dynapack_core)
# Installed as libdynapack (static, or shared with BUILD_SHARED_LIBS), found
# as dynapack::core (cmake/dynapack-install.cmake).
set_target_properties(dynapack_core PROPERTIES OUTPUT_NAME dynapack EXPORT_NAME core
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
# dynapack/version.h from project(VERSION).
configure_file(include/dynapack/version.h.in "${CMAKE_CURRENT_BINARY_DIR}/include/dynapack/version.h" @ONLY)
target_include_directories(dynapack_core
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
         $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE src)
target_compile_features(dynapack_core PUBLIC cxx_std_17)
# Pieces code and decode on std::thread.
find_package(Threads REQUIRED)
target_link_libraries(dynapack_core PUBLIC Threads::Threads)
set_target_properties(dynapack_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
# Replica's floating-point maths must round identically in encoder and
# decoder on every build: no contraction into FMA, no fast-math.
target_compile_options(dynapack_core PRIVATE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-ffp-contract=off -fno-fast-math -Wall -Wextra>)

install(TARGETS dynapack_core EXPORT dynapackTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES include/dynapack/dynapack.h "${CMAKE_CURRENT_BINARY_DIR}/include/dynapack/version.h"
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/dynapack)
