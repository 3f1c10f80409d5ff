// The OBJ frame reader (Tools/io/obj_io.h). ReadObj takes a path, so each
// input goes through a temporary file. A file it reads has face indices
// within its vertices (every index written, not only as truncated to 32
// bits), reads to the same points without its faces, and writes (WriteObj)
// to a file that reads back to the same points and triangles.
#include <unistd.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "frame_files.h"
#include "fuzz_check.h"
#include "obj_io.h"

namespace dynapack::fuzz {
namespace {

// A file of its own for this process, removed at exit.
class ScratchFile {
 public:
  explicit ScratchFile(const char* suffix) {
    const char* dir = std::getenv("TMPDIR");
    path_ = std::string(dir && *dir ? dir : "/tmp") + "/dynapack-obj-fuzz-" + std::to_string(getpid()) + suffix;
  }
  ~ScratchFile() { std::remove(path_.c_str()); }
  const std::string& Write(const uint8_t* data, size_t size) {
    std::FILE* f = std::fopen(path_.c_str(), "wb");
    FUZZ_CHECK(f, "cannot write %s", path_.c_str());
    FUZZ_CHECK(std::fwrite(data, 1, size, f) == size);
    std::fclose(f);
    return path_;
  }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

bool SamePoints(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i)
    if (std::memcmp(&a[i], &b[i], 8) != 0 && !(std::isnan(a[i]) && std::isnan(b[i]))) return false;
  return true;
}

// The largest positive face index the text names, found the way ReadObj
// tokenizes a face line: "f" and a blank after leading blanks, indices
// separated by blanks.
int64_t LargestFaceIndex(const char* p, const char* end) {
  auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
  int64_t largest = 0;
  while (p < end) {
    const char* eol = static_cast<const char*>(std::memchr(p, '\n', size_t(end - p)));
    if (!eol) eol = end;
    while (p < eol && blank(*p)) ++p;
    if (eol - p >= 2 && p[0] == 'f' && (p[1] == ' ' || p[1] == '\t')) {
      for (p += 2; p < eol;) {
        while (p < eol && blank(*p)) ++p;
        int64_t index = 0;
        const std::from_chars_result r = std::from_chars(p, eol, index);
        if (r.ec == std::errc() && index > largest) largest = index;
        p = r.ptr;
        while (p < eol && !blank(*p)) ++p;
      }
    }
    p = eol + 1;
  }
  return largest;
}

}  // namespace
}  // namespace dynapack::fuzz

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace dynapack;
  using namespace dynapack::fuzz;
  static ScratchFile input(".obj"), written(".written.obj");
  const std::string& path = input.Write(data, size);
  Result<io::MeshFrame> with_faces = io::ReadObj(path, true);
  Result<io::MeshFrame> points_only = io::ReadObj(path, false);
  if (!with_faces.ok()) return 0;
  const io::MeshFrame& frame = with_faces.value();
  FUZZ_CHECK(frame.xyz.size() % 3 == 0 && frame.triangles.size() % 3 == 0);
  for (uint32_t v : frame.triangles) FUZZ_CHECK(v < frame.num_vertices(), "vertex %u of %u", v, frame.num_vertices());
  const char* text = reinterpret_cast<const char*>(data);
  const int64_t largest = LargestFaceIndex(text, text + size);
  FUZZ_CHECK(largest <= int64_t(frame.num_vertices()), "face index %lld accepted with %u vertices",
             static_cast<long long>(largest), frame.num_vertices());

  FUZZ_CHECK(points_only.ok(), "reads with faces but not without: %s", points_only.status().message().c_str());
  FUZZ_CHECK(points_only.value().triangles.empty() && SamePoints(points_only.value().xyz, frame.xyz));

  Status s = io::WriteObj(written.path(), frame.xyz.data(), frame.num_vertices(), frame.triangles);
  FUZZ_CHECK(s.ok(), "%s", s.message().c_str());
  Result<io::MeshFrame> again = io::ReadObj(written.path(), true);
  FUZZ_CHECK(again.ok(), "WriteObj's file does not read: %s", again.status().message().c_str());
  FUZZ_CHECK(SamePoints(again.value().xyz, frame.xyz) && again.value().triangles == frame.triangles,
             "WriteObj's file reads to another frame");
  return 0;
}
