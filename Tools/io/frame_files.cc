#include "frame_files.h"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>

#include "obj_io.h"

namespace dynapack::io {
namespace fs = std::filesystem;

namespace {

std::string Lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool IsMeshFile(const fs::path& p) {
  const std::string ext = Lower(p.extension().string());
#ifdef DYNAPACK_HAVE_VTK_IO
  if (IsVtkFrameFile(p.string())) return true;
#endif
  return ext == ".obj";
}

}  // namespace

bool NaturalLess(const std::string& a, const std::string& b) {
  size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    if (std::isdigit(static_cast<unsigned char>(a[i])) && std::isdigit(static_cast<unsigned char>(b[j]))) {
      size_t ie = i, je = j;
      while (ie < a.size() && std::isdigit(static_cast<unsigned char>(a[ie]))) ++ie;
      while (je < b.size() && std::isdigit(static_cast<unsigned char>(b[je]))) ++je;
      // Compare digit runs by value: strip leading zeros, then length, then text.
      size_t is = i, js = j;
      while (is + 1 < ie && a[is] == '0') ++is;
      while (js + 1 < je && b[js] == '0') ++js;
      if (ie - is != je - js) return ie - is < je - js;
      const int c = a.compare(is, ie - is, b, js, je - js);
      if (c != 0) return c < 0;
      i = ie;
      j = je;
    } else {
      if (a[i] != b[j]) return a[i] < b[j];
      ++i;
      ++j;
    }
  }
  return a.size() - i < b.size() - j;
}

Result<std::vector<FrameSource>> ListFrames(const std::vector<std::string>& inputs) {
  std::vector<FrameSource> frames;
  for (const std::string& input : inputs) {
    std::error_code ec;
    if (fs::is_directory(input, ec)) {
      std::vector<std::string> names;
      for (const auto& entry : fs::directory_iterator(input, ec))
        if (entry.is_regular_file() && IsMeshFile(entry.path())) names.push_back(entry.path().string());
      if (ec) return Status(StatusCode::kIoError, "cannot list '" + input + "': " + ec.message());
      if (names.empty())
        return Status(StatusCode::kInvalidArgument, "directory '" + input + "' holds no mesh files");
      std::sort(names.begin(), names.end(), [](const std::string& x, const std::string& y) {
        return NaturalLess(fs::path(x).filename().string(), fs::path(y).filename().string());
      });
      for (std::string& n : names) frames.push_back({std::move(n), 0});
    } else if (Lower(fs::path(input).extension().string()) == ".pvd") {
#ifdef DYNAPACK_HAVE_VTK_IO
      Result<std::vector<FrameSource>> pvd = ListPvdFrames(input);
      if (!pvd.ok()) return pvd.status();
      for (FrameSource& f : pvd.value()) frames.push_back(f);
      continue;
#else
      return Status(StatusCode::kUnsupported, "'" + input + "': .pvd needs a build with VTK");
#endif
    } else if (fs::is_regular_file(input, ec)) {
      frames.push_back({input, 0});
    } else {
      return Status(StatusCode::kInvalidArgument, "input '" + input + "' does not exist");
    }
  }
  // Frames without times of their own count 0, 1, 2, ... (a .pvd gives times).
  bool any_time = false;
  for (const FrameSource& f : frames) any_time |= f.time != 0;
  if (!any_time)
    for (size_t i = 0; i < frames.size(); ++i) frames[i].time = double(i);
  return frames;
}

Result<MeshFrame> ReadFrame(const std::string& path, bool want_triangles) {
  const std::string ext = Lower(fs::path(path).extension().string());
  if (ext == ".obj") return ReadObj(path, want_triangles);
#ifdef DYNAPACK_HAVE_VTK_IO
  if (IsVtkFrameFile(path)) return ReadVtkFrame(path, want_triangles);
#endif
  return Status(StatusCode::kUnsupported,
                "'" + path + "': unsupported mesh format '" + ext + "'"
#ifndef DYNAPACK_HAVE_VTK_IO
                " (this build reads .obj; build with VTK for vtp, vtu, ply, stl, pvd)"
#endif
  );
}

Result<MeshFrame> ReadLaterFrame(const std::string& path,
                                 const std::vector<uint32_t>& first_triangles) {
  if (Lower(fs::path(path).extension().string()) == ".obj") return ReadObj(path, false, &first_triangles);
#ifdef DYNAPACK_HAVE_VTK_IO
  if (IsVtkFrameFile(path)) {
    // VTK's readers parse every cell anyway: compare the triangles once read.
    Result<MeshFrame> frame = ReadVtkFrame(path, true);
    if (!frame.ok()) return frame;
    const std::vector<uint32_t>& triangles = frame.value().triangles;
    if (triangles != first_triangles) {
      const size_t differing = size_t(
          std::mismatch(triangles.begin(), triangles.end(), first_triangles.begin(), first_triangles.end()).first -
          triangles.begin()) / 3;
      return Status(StatusCode::kInvalidArgument,
                    "'" + path + "': triangle " + std::to_string(differing) +
                        " differs from the first frame's (" + std::to_string(triangles.size() / 3) +
                        " triangles here, " + std::to_string(first_triangles.size() / 3) +
                        " there): every frame must have the first frame's faces");
    }
    return frame;
  }
#endif
  return ReadFrame(path, false);
}

Result<Animation> ReadAnimation(const std::vector<FrameSource>& frames,
                                void (*progress)(size_t, size_t)) {
  Animation a;
  for (size_t i = 0; i < frames.size(); ++i) {
    Result<MeshFrame> f = i == 0 ? ReadFrame(frames[i].path, true) : ReadLaterFrame(frames[i].path, a.triangles);
    if (!f.ok()) return f.status();
    if (i == 0) {
      a.num_vertices = f.value().num_vertices();
      a.triangles = std::move(f.value().triangles);
      a.is_double = f.value().is_double;
    } else if (f.value().num_vertices() != a.num_vertices) {
      return Status(StatusCode::kInvalidArgument,
                    "'" + frames[i].path + "' has " + std::to_string(f.value().num_vertices()) +
                        " vertices, the first frame " + std::to_string(a.num_vertices));
    }
    a.frames.push_back(std::move(f.value().xyz));
    a.times.push_back(frames[i].time);
    if (progress) progress(i + 1, frames.size());
  }
  return a;
}

Result<std::vector<FrameSource>> UnpackFrameArchive(const std::string& archive,
                                                    const std::string& scratch_dir) {
  std::error_code ec;
  fs::create_directories(scratch_dir, ec);
  if (ec) return Status(StatusCode::kIoError, "cannot create '" + scratch_dir + "'");
  // The stamp names the archive unpacked here (its path, size and time):
  // another archive in the same folder replaces it, never reads its frames.
  const fs::path stamp = fs::path(scratch_dir) / ".unpacked";
  const fs::path absolute = fs::absolute(archive, ec);
  const std::string identity = absolute.string() + "\n" + std::to_string(fs::file_size(archive, ec)) + "\n" +
                               std::to_string(fs::last_write_time(archive, ec).time_since_epoch().count()) + "\n";
  std::string stamped;
  bool ours = false;  // a stamp says this folder holds an archive we unpacked
  if (std::FILE* f = std::fopen(stamp.string().c_str(), "rb")) {
    char buffer[4096];
    stamped.assign(buffer, std::fread(buffer, 1, sizeof buffer, f));
    std::fclose(f);
    ours = true;
  }
  if (stamped != identity) {
    // Only a folder we unpacked into is emptied first.
    if (ours)
      for (const auto& entry : fs::directory_iterator(scratch_dir, ec)) fs::remove_all(entry.path(), ec);
    const std::string command = "tar -xJf '" + archive + "' -C '" + scratch_dir + "'";
    if (std::system(command.c_str()) != 0)
      return Status(StatusCode::kIoError, "cannot unpack '" + archive + "'");
    if (std::FILE* f = std::fopen(stamp.string().c_str(), "wb")) {
      std::fwrite(identity.data(), 1, identity.size(), f);
      std::fclose(f);
    }
  }
  // The frames sit in the one folder that holds mesh files.
  for (const auto& entry : fs::recursive_directory_iterator(scratch_dir, ec)) {
    if (!entry.is_directory()) continue;
    for (const auto& file : fs::directory_iterator(entry.path(), ec))
      if (IsMeshFile(file.path())) return ListFrames({entry.path().string()});
  }
  for (const auto& file : fs::directory_iterator(scratch_dir, ec))
    if (IsMeshFile(file.path())) return ListFrames({scratch_dir});
  return Status(StatusCode::kInvalidArgument, "'" + archive + "' holds no mesh frames");
}

}  // namespace dynapack::io
