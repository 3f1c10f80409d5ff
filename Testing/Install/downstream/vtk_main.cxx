// The installed VTK modules linked from outside the tree: a reader and a
// writer made, and the reader's cheap check run on a file given.
#include <vtkDynapackReader.h>
#include <vtkDynapackWriter.h>
#include <vtkNew.h>

#include <cstdio>

int main(int argc, char* argv[])
{
  vtkNew<vtkDynapackReader> reader;
  vtkNew<vtkDynapackWriter> writer;
  const bool ours = argc > 1 && reader->CanReadFile(argv[1]);
  std::printf("%s and %s: %s %s a .dpk file\n", reader->GetClassName(), writer->GetClassName(),
    argc > 1 ? argv[1] : "(none)", ours ? "is" : "is not");
  return ours ? 0 : 1;
}
