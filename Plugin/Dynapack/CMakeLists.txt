# The plugin: the Readers/ and Writers/ VTK modules plus their server-manager
# proxies (File > Open and File > Save Data for .dpk).
paraview_add_plugin(Dynapack
  VERSION "${PROJECT_VERSION}"
  MODULES Dynapack::IOReader Dynapack::IOWriter
  MODULE_FILES
    "${PROJECT_SOURCE_DIR}/Readers/vtk.module"
    "${PROJECT_SOURCE_DIR}/Writers/vtk.module"
  SERVER_MANAGER_XML
    DynapackReader.xml
    DynapackWriter.xml
  XML_DOCUMENTATION OFF)
