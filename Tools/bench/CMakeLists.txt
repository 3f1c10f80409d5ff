# dynapack-bench: Dynapack against its peers on the same frames. Every peer
# is optional: it is compiled in when its library is found, and the bench
# names the ones it skipped. CI installs them all (see docs/BENCH.md).
add_executable(dynapack-bench
  bench_main.cc
  bench_runner.cc
  bench_report.cc
  codec_registry.cc
  byte_compressors.cc
  dynapack_codec.cc
  delta_codec.cc
  raw_codec.cc
  vtk_xml_codec.cc  # empty unless DYNAPACK_HAVE_VTK_IO
)
target_link_libraries(dynapack-bench PRIVATE dynapack_io)

# dynapack-fields-bench: point and cell fields (docs/BENCH.md).
add_executable(dynapack-fields-bench fields_bench.cc field_cases.cc byte_compressors.cc)
target_link_libraries(dynapack-fields-bench PRIVATE dynapack_io)
target_compile_options(dynapack-fields-bench PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra>)
# Both take bench_common.h's helpers (Tools/).
target_include_directories(dynapack-bench PRIVATE ${PROJECT_SOURCE_DIR}/Tools)
target_include_directories(dynapack-fields-bench PRIVATE ${PROJECT_SOURCE_DIR}/Tools)
target_compile_options(dynapack-bench PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra>)

# Adds a peer's source and macro when its imported target exists.
function(dynapack_bench_peer macro target)
  target_sources(dynapack-bench PRIVATE ${ARGN})
  target_compile_definitions(dynapack-bench PRIVATE ${macro}=1)
  target_link_libraries(dynapack-bench PRIVATE ${target})
  # The fields bench calls fpzip, zfp, xz and zstd directly.
  target_compile_definitions(dynapack-fields-bench PRIVATE ${macro}=1)
  target_link_libraries(dynapack-fields-bench PRIVATE ${target})
endfunction()

set(_found)
set(_missing)

find_package(zstd CONFIG QUIET)
if(TARGET zstd::libzstd_shared)
  set(DYNAPACK_BENCH_ZSTD_TARGET zstd::libzstd_shared)
elseif(TARGET zstd::libzstd_static)
  set(DYNAPACK_BENCH_ZSTD_TARGET zstd::libzstd_static)
else()
  find_package(PkgConfig QUIET)
  if(PkgConfig_FOUND)
    pkg_check_modules(DYNAPACK_BENCH_ZSTD QUIET IMPORTED_TARGET libzstd)
    if(DYNAPACK_BENCH_ZSTD_FOUND)
      set(DYNAPACK_BENCH_ZSTD_TARGET PkgConfig::DYNAPACK_BENCH_ZSTD)
    endif()
  endif()
endif()
if(DYNAPACK_BENCH_ZSTD_TARGET)
  dynapack_bench_peer(DYNAPACK_BENCH_HAVE_ZSTD ${DYNAPACK_BENCH_ZSTD_TARGET} zstd_raw_codec.cc)
  list(APPEND _found zstd)
else()
  list(APPEND _missing "zstd (libzstd-dev)")
endif()

find_package(LibLZMA QUIET)
if(LibLZMA_FOUND)
  target_compile_definitions(dynapack-bench PRIVATE DYNAPACK_BENCH_HAVE_LZMA=1)
  target_link_libraries(dynapack-bench PRIVATE LibLZMA::LibLZMA)
  target_compile_definitions(dynapack-fields-bench PRIVATE DYNAPACK_BENCH_HAVE_LZMA=1)
  target_link_libraries(dynapack-fields-bench PRIVATE LibLZMA::LibLZMA)
  list(APPEND _found xz)
else()
  list(APPEND _missing "xz (liblzma-dev)")
endif()

find_package(draco CONFIG QUIET)
if(TARGET draco::draco)
  dynapack_bench_peer(DYNAPACK_BENCH_HAVE_DRACO draco::draco draco_codec.cc)
  list(APPEND _found draco)
else()
  list(APPEND _missing "draco (libdraco-dev)")
endif()

find_package(meshoptimizer CONFIG QUIET)
if(TARGET meshoptimizer::meshoptimizer AND DYNAPACK_BENCH_ZSTD_TARGET)
  dynapack_bench_peer(DYNAPACK_BENCH_HAVE_MESHOPT meshoptimizer::meshoptimizer meshopt_codec.cc)
  list(APPEND _found meshoptimizer)
else()
  list(APPEND _missing "meshoptimizer (libmeshoptimizer-dev, with libzstd-dev)")
endif()

find_package(fpzip CONFIG QUIET)
if(TARGET fpzip::fpzip)
  dynapack_bench_peer(DYNAPACK_BENCH_HAVE_FPZIP fpzip::fpzip fpzip_codec.cc)
  list(APPEND _found fpzip)
else()
  list(APPEND _missing "fpzip (libfpzip-dev)")
endif()

find_package(zfp CONFIG QUIET)
if(TARGET zfp::zfp)
  dynapack_bench_peer(DYNAPACK_BENCH_HAVE_ZFP zfp::zfp zfp_codec.cc)
  list(APPEND _found zfp)
else()
  list(APPEND _missing "zfp (libzfp-dev)")
endif()

# The plots: a python3 that can import matplotlib (python3-matplotlib).
# A python3 earlier on PATH (pyenv, venv) may lack it, so the system one is
# tried too.
find_package(Python3 COMPONENTS Interpreter QUIET)
set(DYNAPACK_BENCH_PYTHON "" CACHE FILEPATH "python3 with matplotlib for dynapack-bench --plot")
if(NOT DYNAPACK_BENCH_PYTHON)
  foreach(_python ${Python3_EXECUTABLE} /usr/bin/python3)
    if(EXISTS "${_python}")
      execute_process(COMMAND "${_python}" -c "import matplotlib"
                      RESULT_VARIABLE _no_matplotlib OUTPUT_QUIET ERROR_QUIET)
      if(_no_matplotlib EQUAL 0)
        set(DYNAPACK_BENCH_PYTHON "${_python}" CACHE FILEPATH
            "python3 with matplotlib for dynapack-bench --plot" FORCE)
        break()
      endif()
    endif()
  endforeach()
endif()
if(DYNAPACK_BENCH_PYTHON)
  target_compile_definitions(dynapack-bench PRIVATE
    DYNAPACK_BENCH_PYTHON="${DYNAPACK_BENCH_PYTHON}"
    DYNAPACK_BENCH_PLOT_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/plot_rd.py")
  list(APPEND _found "plots (${DYNAPACK_BENCH_PYTHON})")
else()
  list(APPEND _missing "plots (python3-matplotlib)")
endif()

string(REPLACE ";" ", " _found "${_found}")
string(REPLACE ";" ", " _missing "${_missing}")
message(STATUS "dynapack-bench peers: ${_found}")
if(_missing)
  message(STATUS "dynapack-bench skips: ${_missing}")
endif()

# The fields bench on small solver runs: every method runs and every
# Dynapack decode is checked (exact, or within its bound).
add_test(NAME bench_fields_small
  COMMAND dynapack-fields-bench --small --modes lossless,rel:1e-3
          --scratch ${CMAKE_CURRENT_BINARY_DIR}/fields_scratch)
set_tests_properties(bench_fields_small PROPERTIES TIMEOUT 600)
# Meshes of a few hundred points in every mode: a tolerance near the type's
# precision (the sphere's temperature at rel 1e-4) must be kept, not refused.
add_test(NAME bench_fields_tiny
  COMMAND dynapack-fields-bench --tiny
          --scratch ${CMAKE_CURRENT_BINARY_DIR}/fields_tiny_scratch)
set_tests_properties(bench_fields_tiny PROPERTIES TIMEOUT 600)
if(DYNAPACK_VTK_IO_SOURCES)
  add_test(NAME cli_fields
    COMMAND ${CMAKE_COMMAND} -DDYNAPACK=$<TARGET_FILE:dynapack>
            -DFIELDS_BENCH=$<TARGET_FILE:dynapack-fields-bench>
            -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_fields
            -P ${PROJECT_SOURCE_DIR}/Testing/Core/cli_fields_test.cmake)
endif()

# CI's short bench on a slice of the chicken: every built-in method must run,
# and the acceptance of issue 4 must hold on it.
set(DYNAPACK_BENCH_CHICKEN "${DYNAPACK_EXTERNAL_DATA_DIR}/chicken-crossing-obj.tar.xz")
if(EXISTS "${DYNAPACK_BENCH_CHICKEN}")
  add_test(NAME bench_chicken_slice
    COMMAND dynapack-bench --frames 0:40 --runs 1 --acceptance
            --scratch ${CMAKE_CURRENT_BINARY_DIR}/bench_scratch
            ${DYNAPACK_BENCH_CHICKEN})
  set_tests_properties(bench_chicken_slice PROPERTIES TIMEOUT 600)
  if(DYNAPACK_BENCH_PYTHON)
    add_test(NAME bench_chicken_plot
      COMMAND dynapack-bench --frames 0:20 --runs 1 --bits 8,12
              --methods dynapack-elp,draco,zfp
              --scratch ${CMAKE_CURRENT_BINARY_DIR}/bench_scratch_plot
              --plot ${CMAKE_CURRENT_BINARY_DIR}/bench_plots
              ${DYNAPACK_BENCH_CHICKEN})
    set_tests_properties(bench_chicken_plot PROPERTIES TIMEOUT 300)
  endif()
else()
  message(STATUS "dynapack-bench: ${DYNAPACK_BENCH_CHICKEN} missing, no bench test")
endif()
