// Shared by the benchmark programs: a temporary folder, loading an
// animation given as frame files, a directory or a .tar.xz archive, and
// coding it in memory.
#ifndef DYNAPACK_TOOLS_BENCH_COMMON_H_
#define DYNAPACK_TOOLS_BENCH_COMMON_H_

#include <dynapack/dynapack.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "frame_files.h"

namespace dynapack::bench {

// A new folder PREFIX-XXXXXX in the system's temp folder, removed with all
// it holds when this goes out of scope, on an error as on success: what a
// run unpacks is not left in whatever folder it ran in.
class TemporaryFolder {
 public:
  static Result<TemporaryFolder> Create(const std::string& prefix) {
    std::error_code error;
    const std::filesystem::path system_temp = std::filesystem::temp_directory_path(error);
    if (error) return Status(StatusCode::kIoError, "no temp folder: " + error.message());
    // mkdtemp picks a name no one else has and creates it in one step.
    std::string name = (system_temp / (prefix + "-XXXXXX")).string();
    if (!mkdtemp(name.data()))
      return Status(StatusCode::kIoError, "cannot create " + name + ": " + std::strerror(errno));
    return TemporaryFolder(std::move(name));
  }
  TemporaryFolder(TemporaryFolder&& other) noexcept : path_(std::exchange(other.path_, {})) {}
  TemporaryFolder& operator=(TemporaryFolder&&) = delete;
  ~TemporaryFolder() {
    std::error_code ignored;  // nothing is left to do about a folder that will not go
    if (!path_.empty()) std::filesystem::remove_all(path_, ignored);
  }
  const std::string& path() const { return path_; }

 private:
  explicit TemporaryFolder(std::string path) : path_(std::move(path)) {}
  std::string path_;
};

// inputs: frame files, a directory, or one .tar.xz, unpacked into `scratch`
// (kept) or, without one, into a temporary folder gone once the frames are
// in memory.
inline Result<io::Animation> LoadAnimation(const std::vector<std::string>& inputs,
                                           const std::string& scratch = {}) {
  const bool archive = inputs.size() == 1 && inputs[0].size() > 7 &&
                       inputs[0].compare(inputs[0].size() - 7, 7, ".tar.xz") == 0;
  if (archive && scratch.empty()) {
    Result<TemporaryFolder> folder = TemporaryFolder::Create("dynapack-frames");
    if (!folder.ok()) return folder.status();
    return LoadAnimation(inputs, folder.value().path());
  }
  Result<std::vector<io::FrameSource>> frames =
      archive ? io::UnpackFrameArchive(inputs[0], scratch) : io::ListFrames(inputs);
  if (!frames.ok()) return frames.status();
  return io::ReadAnimation(frames.value());
}

inline Bounds SequenceBounds(const io::Animation& a) {
  Bounds b;
  bool first = true;
  for (const auto& frame : a.frames)
    for (size_t i = 0; i < frame.size(); ++i) {
      const int k = int(i % 3);
      if (first || frame[i] < b.min[k]) b.min[k] = frame[i];
      if (first || frame[i] > b.max[k]) b.max[k] = frame[i];
      if (k == 2) first = false;
    }
  return b;
}

// Encodes the whole animation into memory.
inline Result<std::vector<uint8_t>> EncodeInMemory(const io::Animation& a,
                                                   const EncoderOptions& options) {
  MemorySink sink;
  Mesh mesh{a.num_vertices, a.triangles};
  Result<std::unique_ptr<Encoder>> encoder = Encoder::Open(&sink, mesh, options);
  if (!encoder.ok()) return encoder.status();
  for (size_t f = 0; f < a.frames.size(); ++f) {
    Status s = encoder.value()->PushFrame(a.frames[f].data(), a.times[f]);
    if (!s.ok()) return s;
  }
  Status s = encoder.value()->Finish();
  if (!s.ok()) return s;
  return sink.TakeBytes();
}

// Of an even count, the mean of the middle two.
inline double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n == 0 ? 0 : n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2;
}

inline double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace dynapack::bench

#endif  // DYNAPACK_TOOLS_BENCH_COMMON_H_
