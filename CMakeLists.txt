cmake_minimum_required(VERSION 3.16)
# C is enabled because VTK::mpi (ParaView builds) links MPI::MPI_C.
project(Dynapack VERSION 1.0.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(DYNAPACK_WITH_VTK "Build the VTK reader/writer modules against plain VTK" OFF)
option(DYNAPACK_WITH_PARAVIEW "Build the ParaView plugin (reader, writer)" OFF)
option(DYNAPACK_BUILD_TESTS "Build the GoogleTest suite" ON)
option(DYNAPACK_BUILD_BENCH "Build dynapack-bench (peers are optional)" ON)
option(DYNAPACK_BUILD_FUZZERS "Build the libFuzzer targets of Testing/Fuzz (clang, ASan and UBSan)" OFF)
set(DYNAPACK_SANITIZERS "" CACHE STRING "Sanitizers for every target, e.g. address,undefined")

# Test and benchmark data kept outside the repository (the animations of
# ../shared/data): the tests and benchmarks that need it are skipped, with
# a message, where it is not.
set(DYNAPACK_EXTERNAL_DATA "${PROJECT_SOURCE_DIR}/../shared/data"
  CACHE PATH "Folder of the external test animations (chicken-crossing-obj.tar.xz, ...)")
get_filename_component(DYNAPACK_EXTERNAL_DATA_DIR "${DYNAPACK_EXTERNAL_DATA}" ABSOLUTE)
if(NOT IS_DIRECTORY "${DYNAPACK_EXTERNAL_DATA_DIR}")
  message(STATUS "Dynapack: no external data at ${DYNAPACK_EXTERNAL_DATA_DIR}: "
                 "the tests and benchmarks on it are skipped")
endif()

include(GNUInstallDirs)
include(cmake/dynapack-limits.cmake)
include(cmake/dynapack-sanitizers.cmake)
if(DYNAPACK_BUILD_TESTS)
  enable_testing()
endif()

# Find ParaView / VTK before the tools so the CLI can read VTK formats.
if(DYNAPACK_WITH_PARAVIEW OR DYNAPACK_WITH_VTK)
  include(cmake/dynapack-vtk.cmake)
endif()

add_subdirectory(Core)
include(cmake/dynapack-install.cmake)
add_subdirectory(Tools)
if(DYNAPACK_BUILD_TESTS)
  add_subdirectory(Testing)
endif()
if(DYNAPACK_BUILD_TESTS OR DYNAPACK_BUILD_FUZZERS)
  add_subdirectory(Testing/Fuzz)
endif()
if(DYNAPACK_WITH_PARAVIEW)
  add_subdirectory(Plugin)
elseif(DYNAPACK_WITH_VTK)
  include(cmake/dynapack-vtk-modules.cmake)
endif()
