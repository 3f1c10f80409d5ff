/**
 * @class vtkDynapackReader
 * @brief Reads a Dynapack (.dpk) animation as a temporal vtkPolyData source.
 *
 * TIME_STEPS and TIME_RANGE come from the file's frame index (no scan of the
 * frames). An update at time t loads the stored step nearest to t and stamps
 * DATA_TIME_STEP with it. The output has the points in their original order
 * and float/double type, the original cells, the stored point, cell and field
 * data arrays (names, types, components and attribute roles as written), and
 * two field data arrays giving the quantization step and the bound on every
 * coordinate's error. Point and cell arrays can be deselected
 * (PointArrayStatus, CellArrayStatus): a deselected array is not decoded.
 *
 * Scrubbing is cheap: the cells are decoded once and shared by every step's
 * output (same vtkCellArray objects, MTime unchanged), playing forward decodes
 * one frame per step and a jump at most a keyframe interval. Decoded frames
 * are kept (up to DecodedFrameCacheSize MiB), so playing backward or going
 * back to a step already seen decodes nothing. The file is re-opened only
 * when FileName or the file's modification time changes.
 */
#ifndef vtkDynapackReader_h
#define vtkDynapackReader_h

#include "DynapackIOReaderModule.h"  // for export macro
#include "vtkPolyDataAlgorithm.h"

class vtkDataArraySelection;

class DYNAPACKIOREADER_EXPORT vtkDynapackReader : public vtkPolyDataAlgorithm
{
public:
  static vtkDynapackReader* New();
  vtkTypeMacro(vtkDynapackReader, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// The .dpk file to read.
  vtkSetFilePathMacro(FileName);
  vtkGetFilePathMacro(FileName);
  ///@}

  ///@{
  /// Memory for decoded frames, in MiB (default 256). At least the current
  /// frame is kept whatever the size.
  vtkSetClampMacro(DecodedFrameCacheSize, int, 0, VTK_INT_MAX);
  vtkGetMacro(DecodedFrameCacheSize, int);
  ///@}

  /// 1 when the file starts like a Dynapack stream of a version this reader
  /// knows (magic and major version only: cheap; what is wrong with a
  /// damaged file is reported when it is read), 0 otherwise.
  int CanReadFile(VTK_FILEPATH const char* fileName);

  ///@{
  /// Which point and cell arrays are read (all, by default).
  int GetNumberOfPointArrays();
  const char* GetPointArrayName(int index);
  int GetPointArrayStatus(const char* name);
  void SetPointArrayStatus(const char* name, int status);
  int GetNumberOfCellArrays();
  const char* GetCellArrayName(int index);
  int GetCellArrayStatus(const char* name);
  void SetCellArrayStatus(const char* name, int status);
  vtkDataArraySelection* GetPointDataArraySelection();
  vtkDataArraySelection* GetCellDataArraySelection();
  ///@}

  ///@{
  /// Facts about the open file, valid after UpdateInformation().
  int GetNumberOfTimeSteps();
  double GetQuantizationStep();
  double GetMaxError();
  int GetNumberOfPointsInFile();
  ///@}

  /// Frames the codec has run through its entropy decoder since the file was
  /// opened: one per step when playing forward (tests and benchmarks).
  vtkIdType GetNumberOfFramesDecoded();

  /// Times the file has been opened (tests: stays 1 while scrubbing).
  vtkGetMacro(NumberOfOpens, int);

protected:
  vtkDynapackReader();
  ~vtkDynapackReader() override;

  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

private:
  vtkDynapackReader(const vtkDynapackReader&) = delete;
  void operator=(const vtkDynapackReader&) = delete;

  // Opens the file unless it is already open and unchanged on disk.
  bool OpenIfNeeded();

  char* FileName = nullptr;
  int DecodedFrameCacheSize = 256;
  int NumberOfOpens = 0;
  struct vtkInternals;
  vtkInternals* Internals;
};

#endif
