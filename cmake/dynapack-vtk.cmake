# Finds ParaView (DYNAPACK_WITH_PARAVIEW) or plain VTK (DYNAPACK_WITH_VTK) and
# tells the tools which VTK readers to compile in. Included by the top-level
# CMakeLists.txt before Core/ and Tools/.
#
# Sets:
#   DYNAPACK_VTK_IO_SOURCES    sources added to the dynapack_io library
#   DYNAPACK_VTK_IO_LIBRARIES  VTK targets they link
#
# On Debian, plain VTK is ParaView's bundled VTK (python3-paraview conflicts
# with libvtk9-dev); pass -DVTK_DIR=... for another VTK.

# VTK modules behind the tools' frame files (vtp, vtu, ply, stl, legacy vtk,
# pvd), the Dynapack modules and their tests and examples.
set(_dynapack_vtk_components
  CommonCore CommonDataModel CommonExecutionModel FiltersCore FiltersGeometry IOCore IOGeometry IOLegacy
  IOPLY IOXML IOXMLParser ParallelCore)

set(_dynapack_paraview_hint "/usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/paraview-5.11")

if(DYNAPACK_WITH_PARAVIEW)
  # VTK::mpi links MPI::MPI_C: find it first (C is enabled by the project).
  find_package(MPI COMPONENTS C)
  # Components only: a bare find_package(ParaView) wants Qt and many more
  # -dev packages.
  find_package(ParaView REQUIRED
    COMPONENTS RemotingServerManager VTKExtensionsCore
    HINTS "${_dynapack_paraview_hint}")
  # ParaView's config only brings the VTK modules its components need.
  find_package(VTK REQUIRED
    COMPONENTS ${_dynapack_vtk_components}
    PATHS "${ParaView_DIR}/vtk" NO_DEFAULT_PATH)
  message(STATUS "Dynapack: ParaView ${ParaView_VERSION} (VTK ${VTK_VERSION})")
else()
  # Debian's bundled VTK is built for the system Python: use that one, not a
  # python3 found first on PATH (pyenv, venv) that has no vtkmodules.
  if(NOT DEFINED Python3_EXECUTABLE AND NOT DEFINED VTK_DIR AND
     EXISTS "${_dynapack_paraview_hint}/vtk" AND EXISTS "/usr/bin/python3")
    set(Python3_EXECUTABLE "/usr/bin/python3")
  endif()
  find_package(VTK REQUIRED
    COMPONENTS ${_dynapack_vtk_components}
    HINTS "${_dynapack_paraview_hint}/vtk")
  message(STATUS "Dynapack: VTK ${VTK_VERSION} at ${VTK_DIR}")
endif()

set(DYNAPACK_VTK_IO_SOURCES "${PROJECT_SOURCE_DIR}/Tools/io/vtk_frames.cc")
set(DYNAPACK_VTK_IO_LIBRARIES
  VTK::CommonCore VTK::CommonDataModel VTK::FiltersGeometry VTK::IOGeometry VTK::IOLegacy VTK::IOPLY VTK::IOXML
  VTK::IOXMLParser)
unset(_dynapack_vtk_components)
unset(_dynapack_paraview_hint)
