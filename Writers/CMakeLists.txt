configure_file(vtkDynapackLimits.h.in "${CMAKE_CURRENT_BINARY_DIR}/vtkDynapackLimits.h" @ONLY)
vtk_module_add_module(Dynapack::IOWriter
  CLASSES vtkDynapackWriter
  HEADERS "${CMAKE_CURRENT_BINARY_DIR}/vtkDynapackLimits.h")
vtk_module_link(Dynapack::IOWriter PRIVATE dynapack::core)
