/**
 * @class vtkDynapackWriter
 * @brief Writes every time step of a data set into one Dynapack file.
 *
 * With WriteAllTimeSteps (the default) one Write() runs the upstream pipeline
 * once per input time step and streams each step into the file, holding no
 * more frames than the codec needs. Without time steps it writes one frame.
 *
 * The points are quantized: MaxError, when > 0, bounds the error on every
 * coordinate; otherwise QuantizationBits applies to the first frame's
 * bounding box (a streaming writer cannot see later frames) and the step then
 * stays fixed for the file. With Lossless they are kept bit-exact instead.
 * The original cells (polygons of any size, vertices, lines, strips) are kept
 * exactly. Point and cell data arrays are coded step by step like the
 * positions: losslessly by default (bit-exact, NaN and infinities too), or
 * within the tolerance ArrayTolerances gives them ("NAME=ABS",
 * "NAME=rel:REL" relative to the array's range over all steps, "*" for every
 * array not named; entries separated by ';'); integer arrays are always
 * lossless. A relative tolerance makes the writer run over the steps once
 * first for the ranges. Field data, string arrays and arrays that only later
 * steps have are stored as they are.
 *
 * Input that is not a vtkPolyData (an unstructured grid, a multiblock such
 * as an Exodus or OpenFOAM reader gives) is made into one: the blocks are
 * appended, with their block index kept as the cell array "BlockId", and the
 * outer surface is taken as vtkDataSetSurfaceFilter does, with the point and
 * cell data of the surface carried over.
 *
 * Connectivity that changes between steps is refused with an error naming the
 * step; the file is written beside its final name and only replaces it once
 * complete, so a failed write never leaves a partial file in place of a good
 * one.
 *
 * Under MPI (a global controller with several processes) each process asks
 * for its piece, the pieces are gathered on process 0, which writes the
 * file; every process runs the same time loop and stops when any fails.
 */
#ifndef vtkDynapackWriter_h
#define vtkDynapackWriter_h

#include "DynapackIOWriterModule.h"  // for export macro
#include "vtkDynapackLimits.h"  // for the ranges of QuantizationBits and ReferenceWindow
#include "vtkSmartPointer.h"  // for vtkSmartPointer
#include "vtkWriter.h"

#include <string>  // for ArrayTolerances

class vtkDataObject;
class vtkPolyData;

class DYNAPACKIOWRITER_EXPORT vtkDynapackWriter : public vtkWriter
{
public:
  static vtkDynapackWriter* New();
  vtkTypeMacro(vtkDynapackWriter, vtkWriter);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Values of Predictor, as in dynapack::Predictor.
  enum PredictorType
  {
    SPACE = 0,   // parallelogram in the same frame
    TIME = 1,    // the vertex's position in the previous frame
    ELP = 2,     // extended Lorenzo: exact for translations
    REPLICA = 3, // exact for rigid motions with uniform scaling
    AUTO = 4     // per step, the rule that fits it best (slower to decode)
  };

  ///@{
  vtkSetFilePathMacro(FileName);
  vtkGetFilePathMacro(FileName);
  ///@}

  ///@{
  /// The space-time predictor (default ELP).
  vtkSetClampMacro(Predictor, int, SPACE, AUTO);
  vtkGetMacro(Predictor, int);
  ///@}

  ///@{
  /// Bits per coordinate over the first frame's largest extent (default 12).
  vtkSetClampMacro(QuantizationBits, int, 1, DYNAPACK_VTK_MAX_BITS);
  vtkGetMacro(QuantizationBits, int);
  ///@}

  ///@{
  /// The bound on every coordinate's error; wins over QuantizationBits when
  /// > 0 (default 0: use the bits).
  vtkSetClampMacro(MaxError, double, 0.0, VTK_DOUBLE_MAX);
  vtkGetMacro(MaxError, double);
  ///@}

  ///@{
  /// Every KeyframeInterval-th frame is coded alone, so a jump decodes at
  /// most that many frames (default 0: only the first frame).
  vtkSetClampMacro(KeyframeInterval, int, 0, VTK_INT_MAX);
  vtkGetMacro(KeyframeInterval, int);
  ///@}

  ///@{
  /// How many frames back a frame may be predicted from (1 to
  /// DYNAPACK_VTK_MAX_REFERENCE_WINDOW, 255). 1, the default, is the
  /// paper's scheme: each frame from the one before. More lets a looped or
  /// periodic animation be coded from its last cycle; a reader then holds
  /// up to ReferenceWindow + 1 frames.
  vtkSetClampMacro(ReferenceWindow, int, 1, DYNAPACK_VTK_MAX_REFERENCE_WINDOW);
  vtkGetMacro(ReferenceWindow, int);
  ///@}

  ///@{
  /// Positions bit-exact (default off: quantized). Arrays keep their own
  /// setting (lossless unless ArrayTolerances says otherwise).
  vtkSetMacro(Lossless, vtkTypeBool);
  vtkGetMacro(Lossless, vtkTypeBool);
  vtkBooleanMacro(Lossless, vtkTypeBool);
  ///@}

  ///@{
  /// Per-array tolerances, "NAME=ABS;NAME2=rel:REL;*=rel:REL" (default
  /// empty: every array lossless). A name that is no point or cell array of
  /// the input, or a malformed entry, is an error naming it.
  vtkSetStdStringFromCharMacro(ArrayTolerances);
  vtkGetCharFromStdStringMacro(ArrayTolerances);
  ///@}

  ///@{
  /// Write every input time step into the file (default on).
  vtkSetMacro(WriteAllTimeSteps, vtkTypeBool);
  vtkGetMacro(WriteAllTimeSteps, vtkTypeBool);
  vtkBooleanMacro(WriteAllTimeSteps, vtkTypeBool);
  ///@}

  /// The input time steps seen by the last RequestInformation.
  vtkGetMacro(NumberOfTimeSteps, int);

  /// Size of the last file written, 0 when the last write failed.
  vtkGetMacro(FileSize, vtkTypeUInt64);

protected:
  vtkDynapackWriter();
  ~vtkDynapackWriter() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  // vtkWriter dispatches only REQUEST_DATA; the time loop needs the other two.
  vtkTypeBool ProcessRequest(vtkInformation* request, vtkInformationVector** inputVector,
    vtkInformationVector* outputVector) override;
  virtual int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*);
  virtual int RequestUpdateExtent(vtkInformation*, vtkInformationVector**, vtkInformationVector*);
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  /// Appends the current input (one time step) to the file being written,
  /// opening it at the first step.
  void WriteData() override;

private:
  vtkDynapackWriter(const vtkDynapackWriter&) = delete;
  void operator=(const vtkDynapackWriter&) = delete;

  // The whole data set on process 0 (the input itself when serial), nullptr
  // elsewhere.
  vtkSmartPointer<vtkPolyData> GatherPieces(vtkPolyData* input);
  // The input as a polydata: itself, or its blocks appended and surfaced.
  vtkSmartPointer<vtkPolyData> AsPolyData(vtkDataObject* input);
  // First pass: the ranges of the arrays a tolerance applies to.
  void ScanRanges(vtkPolyData* input);
  bool OpenFile(vtkPolyData* input);
  bool AppendFrame(vtkPolyData* input, double time);
  // Drops the file being written; the temporary file goes with it.
  void Abandon();

  char* FileName = nullptr;
  int Predictor = ELP;
  int QuantizationBits = 12;
  double MaxError = 0;
  int KeyframeInterval = 0;
  int ReferenceWindow = 1;
  vtkTypeBool Lossless = 0;
  std::string ArrayTolerances;
  vtkTypeBool WriteAllTimeSteps = 1;
  int NumberOfTimeSteps = 0;
  int CurrentTimeIndex = 0;
  vtkTypeUInt64 FileSize = 0;

  struct vtkInternals;
  vtkInternals* Internals;
};

#endif
