# vtkDynapackLayout is the VTK side of the file format (cells and arrays next
# to the codec's triangles); the writer module uses it too, so the two cannot
# drift. It is C++ only.
vtk_module_add_module(Dynapack::IOReader
  CLASSES vtkDynapackReader
  NOWRAP_CLASSES vtkDynapackLayout)
vtk_module_link(Dynapack::IOReader PRIVATE dynapack::core)
