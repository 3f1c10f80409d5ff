# C++ tests of the VTK reader and writer modules, and of the tools' VTK frame
# files. Added by Plugin/CMakeLists.txt (ParaView builds) and by
# cmake/dynapack-vtk-modules.cmake (plain VTK builds).

add_executable(TestDynapackReaderWriter TestDynapackReaderWriter.cxx)
target_link_libraries(TestDynapackReaderWriter PRIVATE
  Dynapack::IOReader Dynapack::IOWriter
  VTK::CommonCore VTK::CommonDataModel VTK::CommonExecutionModel VTK::vtksys)
add_test(NAME vtk_reader_writer
  COMMAND TestDynapackReaderWriter "${CMAKE_CURRENT_BINARY_DIR}/reader_writer"
          "${PROJECT_SOURCE_DIR}/Testing/Data/damaged/frame3-length-flipped.dpk")

add_executable(TestVtkFrameFiles TestVtkFrameFiles.cxx)
target_link_libraries(TestVtkFrameFiles PRIVATE
  dynapack_io VTK::CommonCore VTK::CommonDataModel VTK::IOGeometry VTK::IOLegacy VTK::IOPLY
  VTK::IOXML)
add_test(NAME vtk_frame_files
  COMMAND TestVtkFrameFiles "${CMAKE_CURRENT_BINARY_DIR}/frame_files")

# The README examples (docs/examples), run as written on the chicken; the
# pvpython tests in Testing/Python use the same frames.
# The full 400 frames where the shared data is, else the bundled 40.
set(_dynapack_chicken "${DYNAPACK_EXTERNAL_DATA_DIR}/chicken-crossing-obj.tar.xz")
if(NOT EXISTS "${_dynapack_chicken}")
  set(_dynapack_chicken "${PROJECT_SOURCE_DIR}/Data/chicken-40.tar.xz")
endif()
set(DYNAPACK_CHICKEN_ARCHIVE "${_dynapack_chicken}"
  CACHE FILEPATH "Chicken Crossing OBJ frames (.tar.xz) for the chicken tests")
if(NOT EXISTS "${DYNAPACK_CHICKEN_ARCHIVE}")
  message(WARNING
    "No chicken frames at DYNAPACK_CHICKEN_ARCHIVE=${DYNAPACK_CHICKEN_ARCHIVE}: "
    "the README and pvpython chicken tests are not registered.")
  set(DYNAPACK_HAVE_CHICKEN OFF CACHE INTERNAL "")
  return()
endif()
set(DYNAPACK_HAVE_CHICKEN ON CACHE INTERNAL "")
# Shared with Testing/Python (a sibling directory scope).
set(DYNAPACK_README_WORK "${CMAKE_CURRENT_BINARY_DIR}/readme" CACHE INTERNAL "")
add_test(NAME readme_prepare_chicken
  COMMAND "${CMAKE_COMMAND}" -DARCHIVE=${DYNAPACK_CHICKEN_ARCHIVE}
          -DWORK=${DYNAPACK_README_WORK} -DDYNAPACK=$<TARGET_FILE:dynapack>
          -P "${CMAKE_CURRENT_SOURCE_DIR}/prepare_chicken.cmake")
set_tests_properties(readme_prepare_chicken PROPERTIES FIXTURES_SETUP readme_chicken)

add_executable(vtk_pipeline "${PROJECT_SOURCE_DIR}/docs/examples/vtk_pipeline.cxx")
target_link_libraries(vtk_pipeline PRIVATE
  Dynapack::IOReader Dynapack::IOWriter VTK::CommonDataModel VTK::FiltersCore)
add_test(NAME readme_vtk_pipeline
  COMMAND vtk_pipeline chicken.dpk chicken-normals.dpk
  WORKING_DIRECTORY "${DYNAPACK_README_WORK}")
set_tests_properties(readme_vtk_pipeline PROPERTIES FIXTURES_REQUIRED readme_chicken)
