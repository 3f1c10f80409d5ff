# The Readers/ and Writers/ VTK modules against plain VTK (no ParaView), with
# their Python wrapping. Included by the top-level CMakeLists.txt at the end
# when DYNAPACK_WITH_VTK is on and DYNAPACK_WITH_PARAVIEW is off.

# Shared modules, as VTK's own: C++ programs and the Python modules then use
# one copy of each (and the Core, linked in privately, is not exported).
set(BUILD_SHARED_LIBS ON)

vtk_module_scan(
  MODULE_FILES
    "${PROJECT_SOURCE_DIR}/Readers/vtk.module"
    "${PROJECT_SOURCE_DIR}/Writers/vtk.module"
  REQUEST_MODULES Dynapack::IOReader Dynapack::IOWriter
  PROVIDES_MODULES dynapack_vtk_modules
  ENABLE_TESTS OFF)

vtk_module_build(
  MODULES ${dynapack_vtk_modules}
  PACKAGE DynapackVTK
  INSTALL_EXPORT DynapackVTK
  HEADERS_DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/dynapack/vtk"
  CMAKE_DESTINATION "${CMAKE_INSTALL_LIBDIR}/cmake/dynapack"
  VERSION "${PROJECT_VERSION}")

# Python: `from dynapack_vtk import vtkDynapackReader, vtkDynapackWriter`
# (with the VTK the modules were built against on sys.path).
find_package(Python3 COMPONENTS Interpreter Development)
if(Python3_FOUND AND TARGET VTK::WrappingPythonCore)
  vtk_module_python_default_destination(dynapack_python_destination)
  vtk_module_wrap_python(
    MODULES ${dynapack_vtk_modules}
    PYTHON_PACKAGE dynapack_vtk
    MODULE_DESTINATION "${dynapack_python_destination}"
    INSTALL_EXPORT DynapackVTKPython
    CMAKE_DESTINATION "${CMAKE_INSTALL_LIBDIR}/cmake/dynapack"
    BUILD_STATIC OFF
    INSTALL_HEADERS OFF
    TARGET DynapackVTK::Python)
  # The package's __init__.py: import the wrapped classes by their names.
  file(WRITE "${CMAKE_BINARY_DIR}/${dynapack_python_destination}/dynapack_vtk/__init__.py"
    "from .DynapackIOReader import *\nfrom .DynapackIOWriter import *\n")
  install(FILES "${CMAKE_BINARY_DIR}/${dynapack_python_destination}/dynapack_vtk/__init__.py"
    DESTINATION "${dynapack_python_destination}/dynapack_vtk")
  set(DYNAPACK_VTK_PYTHONPATH "${CMAKE_BINARY_DIR}/${dynapack_python_destination}")
else()
  message(STATUS "Dynapack: VTK Python wrapping not available; Python module skipped")
endif()

if(DYNAPACK_BUILD_TESTS)
  add_subdirectory("${PROJECT_SOURCE_DIR}/Testing/VTK" "${CMAKE_BINARY_DIR}/Testing/VTK")
  add_subdirectory("${PROJECT_SOURCE_DIR}/Testing/Python" "${CMAKE_BINARY_DIR}/Testing/Python")
endif()
