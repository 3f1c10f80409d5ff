vtk_module_add_module(Dynapack::IOWriter
  CLASSES vtkDynapackWriter)
vtk_module_link(Dynapack::IOWriter PRIVATE dynapack::core)
