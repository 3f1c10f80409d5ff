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
 * NumberOfPieces > 1 splits the mesh into that many spatially coherent
 * pieces (format 2.2, at most one a cell), each coded on its own in every
 * step, so that a parallel reader decodes only its pieces and pieces code
 * and decode on NumberOfThreads threads.
 *
 * Under MPI (a global controller with several processes) every process asks
 * for its part of the data set and codes it as one piece of the file
 * (NumberOfPieces is not used: one piece per process that holds points);
 * nothing but the coded bytes travels. The processes first agree on one
 * quantization: the first step's bounding box and, for relative tolerances,
 * the arrays' ranges are reduced over all of them, and every process with
 * points must have the same arrays. Process 0 writes the file, numbering the
 * points process 0's first, then process 1's, ... and the cells likewise
 * per kind (every process's verts, then lines, polys, strips, as
 * vtkAppendPolyData would); the other processes write nothing. Every
 * process runs the same time loop; a failure on any of them stops all, each
 * reporting it, and no file replaces the old one. Point and cell arrays
 * that are stored as they are (strings, arrays only later steps have) cannot
 * be split into pieces and are left out with a warning; field data is
 * written from the first process with points.
 */
#ifndef vtkDynapackWriter_h
#define vtkDynapackWriter_h

#include "DynapackIOWriterModule.h"  // for export macro
#include "vtkDynapackLimits.h"  // for the ranges of QuantizationBits, ReferenceWindow, NumberOfPieces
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
    DEFAULT = -1, // the encoder's: AUTO when arrays are coded, else ELP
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
  /// The space-time predictor (default DEFAULT: AUTO when the file codes
  /// arrays, so a velocity array predicts the points; ELP otherwise).
  vtkSetClampMacro(Predictor, int, DEFAULT, AUTO);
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
  /// Pieces the mesh is split into (default 1; 1 to DYNAPACK_VTK_MAX_PIECES,
  /// and no more than the cells). Under MPI each process's part is one piece
  /// whatever this says. ParaView's writer proxy also sets it to the number
  /// of processes when it creates the writer.
  vtkSetClampMacro(NumberOfPieces, int, 1, DYNAPACK_VTK_MAX_PIECES);
  vtkGetMacro(NumberOfPieces, int);
  ///@}

  ///@{
  /// Threads coding pieces at once, or with one piece a step's arrays at
  /// once (default 0: the machine's cores). Under MPI each process codes
  /// its piece on one.
  vtkSetClampMacro(NumberOfThreads, int, 0, VTK_INT_MAX);
  vtkGetMacro(NumberOfThreads, int);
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

  // The input as a polydata: itself, or its blocks appended and surfaced.
  vtkSmartPointer<vtkPolyData> AsPolyData(vtkDataObject* input);
  // First pass: the ranges of the arrays a tolerance applies to (this
  // process's part; ReduceRanges makes them every process's).
  void ScanRanges(vtkPolyData* input);
  void ReduceRanges();
  // The mesh, the coded arrays and the options from the first step.
  bool PrepareFile(vtkPolyData* input);
  bool OpenSink();
  bool OpenFile(vtkPolyData* input);
  // Under MPI, on every process (input null where it failed): this
  // process's piece encoder and, on process 0, the file. True when every
  // process succeeded.
  bool OpenPieces(vtkPolyData* input);
  // Codes the step (this process's part under MPI).
  bool AppendFrame(vtkPolyData* input, double time);
  // Under MPI, on every process: when all are `ok`, the step's bytes of
  // every piece to process 0, into the file. True when every process was ok.
  bool GatherFrame(double time, bool ok);
  // Under MPI: true when `ok` on every process; an error here when only
  // another process failed.
  bool AllProcessesOk(bool ok);
  // Writes the index and trailer; false (with an error) when that failed.
  bool FinishFile();
  // Drops the file being written; the temporary file goes with it.
  void Abandon();

  char* FileName = nullptr;
  int Predictor = DEFAULT;
  int QuantizationBits = 12;
  double MaxError = 0;
  int KeyframeInterval = 0;
  int ReferenceWindow = 1;
  vtkTypeBool Lossless = 0;
  std::string ArrayTolerances;
  int NumberOfPieces = 1;
  int NumberOfThreads = 0;
  vtkTypeBool WriteAllTimeSteps = 1;
  int NumberOfTimeSteps = 0;
  int CurrentTimeIndex = 0;
  vtkTypeUInt64 FileSize = 0;

  struct vtkInternals;
  vtkInternals* Internals;
};

#endif
