# The plugin: the Readers/ and Writers/ VTK modules plus their server-manager
# proxies (File > Open and File > Save Data for .dpk). The writer's ranges
# come from the codec's header (cmake/dynapack-limits.cmake).
configure_file(DynapackWriter.xml.in "${CMAKE_CURRENT_BINARY_DIR}/DynapackWriter.xml" @ONLY)
paraview_add_plugin(Dynapack
  VERSION "${PROJECT_VERSION}"
  MODULES Dynapack::IOReader Dynapack::IOWriter
  MODULE_FILES
    "${PROJECT_SOURCE_DIR}/Readers/vtk.module"
    "${PROJECT_SOURCE_DIR}/Writers/vtk.module"
  SERVER_MANAGER_XML
    DynapackReader.xml
    "${CMAKE_CURRENT_BINARY_DIR}/DynapackWriter.xml"
  XML_DOCUMENTATION OFF)
