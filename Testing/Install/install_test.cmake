# `cmake --install` of this build into a scratch prefix, then a project
# outside the tree (Testing/Install/downstream) configured, built and run
# against it through find_package(dynapack CONFIG), and once more through
# pkg-config. Prints the installed files.
#   -DBUILD=<build dir> -DSOURCE=<repo> -DWORK=<scratch> [-DVTK_DIR=...]
#   [-DPARAVIEW=ON] [-DGENERATOR=...]
include(${SOURCE}/Testing/Core/cli_run.cmake)
file(REMOVE_RECURSE ${WORK})
set(prefix ${WORK}/prefix)
run(${CMAKE_COMMAND} --install ${BUILD} --prefix ${prefix})

file(GLOB_RECURSE installed RELATIVE ${prefix} ${prefix}/*)
list(SORT installed)
string(REPLACE ";" "\n  " listing "${installed}")
message("installed:\n  ${listing}")
set(expected bin/dynapack include/dynapack/dynapack.h include/dynapack/version.h
    "lib[^;]*/libdynapack\\.(a|so)" "lib[^;]*/cmake/dynapack/dynapackConfig\\.cmake"
    "lib[^;]*/cmake/dynapack/dynapackConfigVersion\\.cmake" "lib[^;]*/cmake/dynapack/dynapackTargets\\.cmake"
    "lib[^;]*/pkgconfig/dynapack\\.pc")
if(VTK_DIR)
  list(APPEND expected "lib[^;]*/cmake/dynapack/DynapackVTK-targets\\.cmake")
endif()
if(PARAVIEW)
  list(APPEND expected "lib[^;]*/paraview-5\\.11/plugins/Dynapack/Dynapack\\.so")
endif()
foreach(pattern IN LISTS expected)
  if(NOT "${installed}" MATCHES "(^|;)${pattern}(;|$)")
    message(FATAL_ERROR "not installed: ${pattern}")
  endif()
endforeach()

set(vtk_options)
if(VTK_DIR)
  set(vtk_options -DVTK_DIR=${VTK_DIR} -DEXPECT_VTK_MODULES=ON)
endif()
run(${CMAKE_COMMAND} -S ${SOURCE}/Testing/Install/downstream -B ${WORK}/downstream
    -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=Release ${vtk_options})
run(${CMAKE_COMMAND} --build ${WORK}/downstream)
run(${WORK}/downstream/dynapack_downstream)
if(VTK_DIR)
  run(${WORK}/downstream/dynapack_downstream_vtk ${SOURCE}/Testing/Data/golden-elp.dpk)
endif()

# pkg-config, where the machine has it.
find_program(PKG_CONFIG pkg-config)
if(PKG_CONFIG)
  file(GLOB pc_dir LIST_DIRECTORIES true ${prefix}/lib*/pkgconfig ${prefix}/lib/*/pkgconfig)
  set(ENV{PKG_CONFIG_PATH} "${pc_dir}")
  execute_process(COMMAND ${PKG_CONFIG} --cflags --libs dynapack OUTPUT_VARIABLE flags
                  RESULT_VARIABLE rc OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(rc)
    message(FATAL_ERROR "pkg-config dynapack failed")
  endif()
  separate_arguments(flags UNIX_COMMAND "${flags}")
  # A shared libdynapack outside the loader's path: found through an rpath.
  execute_process(COMMAND ${PKG_CONFIG} --variable=libdir dynapack OUTPUT_VARIABLE libdir
                  OUTPUT_STRIP_TRAILING_WHITESPACE)
  run(c++ -std=c++17 ${SOURCE}/Testing/Install/downstream/main.cc ${flags} -Wl,-rpath,${libdir}
      -o ${WORK}/downstream_pc)
  run(${WORK}/downstream_pc)
endif()
