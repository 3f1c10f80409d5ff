// Reading and writing animation frames as mesh files, for the CLI, the
// benchmarks and the tests. OBJ always; every mesh format VTK reads when the
// tools are built with VTK (DYNAPACK_HAVE_VTK_IO).
#ifndef DYNAPACK_TOOLS_FRAME_FILES_H_
#define DYNAPACK_TOOLS_FRAME_FILES_H_

#include <dynapack/dynapack.h>

#include <optional>
#include <string>
#include <vector>

namespace dynapack::io {

// One frame file and the time it stands for.
struct FrameSource {
  std::string path;
  double time = 0;
};

// One frame read from a file.
struct MeshFrame {
  std::vector<double> xyz;          // 3 per vertex
  std::vector<uint32_t> triangles;  // 3 per triangle (when asked for)
  bool is_double = false;           // the file stored doubles
  // VTK inputs (when asked for triangles): every cell as the file has it,
  // and every point, cell and field array, values in the machine's order.
  std::optional<Cells> cells;
  std::vector<LooseArray> arrays;
  uint32_t num_vertices() const { return uint32_t(xyz.size() / 3); }
};

// Expands the inputs into the animation's frames: a directory gives the mesh
// files in it, ordered by the number in their names (10.obj after 9.obj); a
// .pvd gives its data sets with their times (VTK builds). Other frames get
// their position in the list as time.
Result<std::vector<FrameSource>> ListFrames(const std::vector<std::string>& inputs);

// Reads one frame file, choosing the reader by extension. Triangles (and
// cells) are read only when want_triangles (the first frame); polygons are
// fanned. Arrays are read from VTK files only.
Result<MeshFrame> ReadFrame(const std::string& path, bool want_triangles);
// A frame after the first: its faces must be `first_triangles` (the first
// frame's, as ReadFrame gave them), for the file codes one connectivity.
// Names the file and the first face that differs.
Result<MeshFrame> ReadLaterFrame(const std::string& path,
                                 const std::vector<uint32_t>& first_triangles);

// Whole animation in memory (tests and benchmarks only; the CLI streams).
struct Animation {
  uint32_t num_vertices = 0;
  std::vector<uint32_t> triangles;
  std::vector<std::vector<double>> frames;  // 3 x num_vertices each
  std::vector<double> times;
  bool is_double = false;
};
// `progress` (may be null) is called after each frame read.
Result<Animation> ReadAnimation(const std::vector<FrameSource>& frames,
                                void (*progress)(size_t done, size_t total) = nullptr);

// Unpacks a .tar.xz of frames into `scratch_dir` (with the system's tar) and
// returns the frames found in it, numerically ordered.
Result<std::vector<FrameSource>> UnpackFrameArchive(const std::string& archive,
                                                    const std::string& scratch_dir);

Status WriteObj(const std::string& path, const double* xyz, uint32_t num_vertices,
                const std::vector<uint32_t>& triangles);

// Numeric-aware comparison of file names: "9.obj" < "10.obj".
bool NaturalLess(const std::string& a, const std::string& b);

#ifdef DYNAPACK_HAVE_VTK_IO
// Implemented in vtk_frames.cc (VTK builds only).
bool IsVtkFrameFile(const std::string& path);
Result<MeshFrame> ReadVtkFrame(const std::string& path, bool want_triangles);
Result<std::vector<FrameSource>> ListPvdFrames(const std::string& pvd_path);
Status WriteVtp(const std::string& path, const double* xyz, uint32_t num_vertices,
                const std::vector<uint32_t>& triangles, bool as_double);
// A frame with its cells and arrays (LooseArray carries each array's
// association, role and VTK type).
enum class VtpCompressor { kZlib, kLzma };
Status WriteVtp(const std::string& path, const double* xyz, uint32_t num_vertices,
                const Cells& cells, const std::vector<LooseArray>& arrays, bool as_double,
                VtpCompressor compressor = VtpCompressor::kZlib);
#endif

}  // namespace dynapack::io

#endif  // DYNAPACK_TOOLS_FRAME_FILES_H_
