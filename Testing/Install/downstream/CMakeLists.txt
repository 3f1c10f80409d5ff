# A project outside the tree, as a user's: the codec found where it was
# installed (CMAKE_PREFIX_PATH), linked, run.
cmake_minimum_required(VERSION 3.16)
project(DynapackDownstream LANGUAGES C CXX)
find_package(dynapack 1.0 CONFIG REQUIRED)
add_executable(dynapack_downstream main.cc)
target_link_libraries(dynapack_downstream PRIVATE dynapack::core)
# With the VTK modules installed, their targets come with the package.
if(EXPECT_VTK_MODULES)
  if(NOT (dynapack_VTK_FOUND AND TARGET Dynapack::IOReader AND TARGET Dynapack::IOWriter))
    message(FATAL_ERROR "find_package(dynapack) gave no VTK module targets")
  endif()
  add_executable(dynapack_downstream_vtk vtk_main.cxx)
  target_link_libraries(dynapack_downstream_vtk PRIVATE Dynapack::IOReader Dynapack::IOWriter)
endif()
