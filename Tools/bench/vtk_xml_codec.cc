// A VTK XML PolyData (.vtp) series, one file per frame, through the tools'
// own VTK writer and reader: what ParaView users save today. Only in builds
// with VTK (DYNAPACK_HAVE_VTK_IO); the bytes counted are the files on disk.
#ifdef DYNAPACK_HAVE_VTK_IO

#include <cstdio>
#include <filesystem>
#include <system_error>

#include "codecs.h"
#include "frame_files.h"

namespace dynapack::bench {
namespace {

class VtkXmlCodec : public Codec {
 public:
  explicit VtkXmlCodec(std::string scratch_dir) : scratch_dir_(std::move(scratch_dir)) {}
  std::string method() const override { return "vtk-xml-zlib"; }
  std::string setting() const override { return "float32, appended, zlib"; }
  // float32 points: exact for float32 input.
  bool lossy() const override { return false; }

  Status Prepare(const BenchAnimation&) override {
    std::error_code error;
    std::filesystem::create_directories(scratch_dir_, error);
    if (error) return Status(StatusCode::kIoError, scratch_dir_ + ": " + error.message());
    return Status::Ok();
  }

  Status Encode(const BenchAnimation& animation, Encoded* out) override {
    out->buffers.clear();
    out->files.clear();
    for (uint32_t f = 0; f < animation.num_frames; ++f) {
      char name[32];
      std::snprintf(name, sizeof name, "frame_%05u.vtp", f);
      const std::string path = scratch_dir_ + "/" + name;
      Status status = io::WriteVtp(path, animation.frames[f].data(), animation.num_vertices,
                                   animation.triangles, /*as_double=*/false);
      if (!status.ok()) return status;
      out->files.push_back(path);
    }
    return Status::Ok();
  }

  Status Decode(const DecodeShape& shape, const Encoded& in, float* xyz) override {
    if (in.files.size() != shape.num_frames)
      return Status(StatusCode::kCorruptData, "vtk: one file per frame expected");
    const size_t frame_size = size_t(3) * shape.num_vertices;
    for (uint32_t f = 0; f < shape.num_frames; ++f) {
      auto frame = io::ReadVtkFrame(in.files[f], /*want_triangles=*/false);
      if (!frame.ok()) return frame.status();
      if (frame.value().xyz.size() != frame_size)
        return Status(StatusCode::kCorruptData, in.files[f] + ": wrong vertex count");
      for (size_t j = 0; j < frame_size; ++j) xyz[f * frame_size + j] = float(frame.value().xyz[j]);
    }
    return Status::Ok();
  }

 private:
  std::string scratch_dir_;
};

}  // namespace

std::unique_ptr<Codec> MakeVtkXmlCodec(const std::string& scratch_dir) {
  return std::make_unique<VtkXmlCodec>(scratch_dir);
}

}  // namespace dynapack::bench

#endif  // DYNAPACK_HAVE_VTK_IO
