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
 * when FileName, NumberOfThreads or the file's modification time changes.
 *
 * Pieces (format 2.2, and MPI): the reader handles piece requests. Requester
 * r of N (UPDATE_PIECE_NUMBER, UPDATE_NUMBER_OF_PIECES) reads the file's
 * pieces ceil(r P / N) to ceil((r + 1) P / N) - 1 of its P, so every cell is
 * read by exactly one requester, and one with no piece gets an empty output
 * that still has the arrays (no tuples); a file of one piece goes whole to
 * requester 0. A requester's pieces are decoded each by its own decoder, kept
 * open between steps (playing forward decodes each step once; the last step
 * is kept), and joined: their points once each, in the file's order, and
 * their cells in the file's order, with the point and cell arrays
 * DynapackPointIds and DynapackCellIds (set as global ids) giving the file's
 * numbers when the file has several pieces. A point on a border between two
 * requesters' pieces is in both outputs, with the same value. Field data is
 * in the output of the requester of piece 0. The request for piece 0 of 1
 * (and any requester that gets every piece) reads the whole file as above,
 * in its original point order, the pieces (or a frame's positions and arrays)
 * decoded on NumberOfThreads threads.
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

  ///@{
  /// Threads decoding the file's pieces at once when the whole file is read,
  /// or a frame's positions and arrays at once in a file of one piece
  /// (default 0: the machine's cores).
  vtkSetClampMacro(NumberOfThreads, int, 0, VTK_INT_MAX);
  vtkGetMacro(NumberOfThreads, int);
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
  int GetNumberOfPiecesInFile();
  ///@}

  /// Frames the codec has run through its entropy decoder since the file was
  /// opened (pieces read apart count once each): one per step and piece when
  /// playing forward (tests and benchmarks).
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
  int NumberOfThreads = 0;
  int NumberOfOpens = 0;
  struct vtkInternals;
  vtkInternals* Internals;
};

#endif
