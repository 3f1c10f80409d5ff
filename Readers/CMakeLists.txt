vtk_module_add_module(Dynapack::IOReader
  CLASSES vtkDynapackReader)
vtk_module_link(Dynapack::IOReader PRIVATE dynapack::core)
