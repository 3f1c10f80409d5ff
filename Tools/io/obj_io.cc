#include "obj_io.h"

#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>

namespace dynapack::io {
namespace {

const char* SkipSpaces(const char* p, const char* end) {
  while (p < end && (*p == ' ' || *p == '\t' || *p == '\r')) ++p;
  return p;
}

// A triangle as an OBJ face line writes it (1-based).
std::string ObjFace(int64_t a, int64_t b, int64_t c) {
  return "f " + std::to_string(a + 1) + " " + std::to_string(b + 1) + " " + std::to_string(c + 1);
}

// Why a later frame's faces are refused: the file codes one connectivity.
const char kSameFacesRule[] = ": every frame must have the first frame's faces";

}  // namespace

Result<MeshFrame> ReadObj(const std::string& path, bool want_triangles,
                          const std::vector<uint32_t>* first_triangles) {
  std::string text;
  {
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) return Status(StatusCode::kIoError, "cannot open '" + path + "': " + std::strerror(errno));
    char buffer[1 << 16];
    size_t n;
    while ((n = std::fread(buffer, 1, sizeof buffer, f)) > 0) text.append(buffer, n);
    const bool failed = std::ferror(f) != 0;
    std::fclose(f);
    if (failed) return Status(StatusCode::kIoError, "cannot read '" + path + "'");
  }
  MeshFrame frame;
  frame.is_double = true;  // OBJ is text: keep every digit it gives
  const char* p = text.data();
  const char* end = p + text.size();
  size_t line = 0;
  const bool read_faces = want_triangles || first_triangles;
  std::vector<int64_t> polygon;
  size_t faces = 0, triangles = 0;  // read so far
  // Faces may name vertices defined further down: the largest index is
  // checked against the vertex count at the end (kept 64-bit: no wrapping).
  int64_t largest_index = -1, largest_written = 0;
  size_t largest_line = 0;
  auto fail_at = [&](size_t at, const std::string& why) {
    return Status(StatusCode::kInvalidArgument,
                  "'" + path + "' line " + std::to_string(at) + ": " + why);
  };
  auto fail = [&](const std::string& why) { return fail_at(line, why); };
  // Later frames: each fanned triangle must be the first frame's, in order.
  auto check_against_first = [&](const int64_t* corners) {
    if (3 * triangles + 3 > first_triangles->size())
      return fail("face " + std::to_string(faces) + " is beyond the first frame's " +
                  std::to_string(first_triangles->size() / 3) + " triangles" + kSameFacesRule);
    const uint32_t* expected = first_triangles->data() + 3 * triangles;
    if (corners[0] == expected[0] && corners[1] == expected[1] && corners[2] == expected[2])
      return Status::Ok();
    return fail("face " + std::to_string(faces) + " (" + ObjFace(corners[0], corners[1], corners[2]) +
                ") differs from the first frame's (" + ObjFace(expected[0], expected[1], expected[2]) + ")" +
                kSameFacesRule);
  };
  while (p < end) {
    ++line;
    const char* eol = static_cast<const char*>(std::memchr(p, '\n', size_t(end - p)));
    if (!eol) eol = end;
    const char* q = SkipSpaces(p, eol);
    if (eol - q >= 2 && q[0] == 'v' && (q[1] == ' ' || q[1] == '\t')) {
      q += 2;
      for (int k = 0; k < 3; ++k) {
        q = SkipSpaces(q, eol);
        double x;
        auto [next, ec] = std::from_chars(q, eol, x);
        if (ec != std::errc()) return fail("vertex needs three numbers");
        frame.xyz.push_back(x);
        q = next;
      }
    } else if (read_faces && eol - q >= 2 && q[0] == 'f' && (q[1] == ' ' || q[1] == '\t')) {
      q += 2;
      polygon.clear();
      for (;;) {
        q = SkipSpaces(q, eol);
        if (q >= eol) break;
        int64_t index;
        auto [next, ec] = std::from_chars(q, eol, index);
        if (ec != std::errc()) return fail("bad face index");
        // Skip the /vt/vn parts.
        while (next < eol && *next != ' ' && *next != '\t' && *next != '\r') ++next;
        const int64_t vertices = int64_t(frame.xyz.size() / 3);
        const int64_t resolved = index < 0 ? vertices + index : index - 1;
        if (index == 0 || resolved < 0) return fail("face index " + std::to_string(index) + " is invalid");
        if (resolved > largest_index) largest_index = resolved, largest_written = index, largest_line = line;
        polygon.push_back(resolved);
        q = next;
      }
      if (polygon.size() < 3) return fail("face with fewer than 3 vertices");
      for (size_t k = 1; k + 1 < polygon.size(); ++k, ++triangles) {
        const int64_t corners[3] = {polygon[0], polygon[k], polygon[k + 1]};
        if (first_triangles) {
          Status same = check_against_first(corners);
          if (!same.ok()) return same;
        } else {
          for (int64_t v : corners) frame.triangles.push_back(uint32_t(v));
        }
      }
      ++faces;
    }
    p = eol + 1;
  }
  if (frame.xyz.empty())
    return Status(StatusCode::kInvalidArgument, "'" + path + "' holds no vertices (no 'v x y z' line)");
  const int64_t vertices = int64_t(frame.xyz.size() / 3);
  if (largest_index >= vertices)
    return fail_at(largest_line, "face index " + std::to_string(largest_written) + " is beyond the file's " +
                                     std::to_string(vertices) + " vertices");
  if (first_triangles && 3 * triangles != first_triangles->size())
    return Status(StatusCode::kInvalidArgument,
                  "'" + path + "' has " + std::to_string(triangles) + " triangles, the first frame " +
                      std::to_string(first_triangles->size() / 3) + kSameFacesRule);
  return frame;
}

Status WriteObj(const std::string& path, const double* xyz, uint32_t num_vertices,
                const std::vector<uint32_t>& triangles) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return Status(StatusCode::kIoError, "cannot create '" + path + "': " + std::strerror(errno));
  std::string buffer;
  buffer.reserve(1 << 16);
  char number[32];
  auto flush = [&]() {
    const bool ok = std::fwrite(buffer.data(), 1, buffer.size(), f) == buffer.size();
    buffer.clear();
    return ok;
  };
  bool ok = true;
  for (uint32_t i = 0; i < num_vertices && ok; ++i) {
    buffer += 'v';
    for (int k = 0; k < 3; ++k) {
      // Shortest text that reads back as the same double.
      auto [end, ec] = std::to_chars(number, number + sizeof number, xyz[3 * i + k]);
      buffer += ' ';
      buffer.append(number, end);
    }
    buffer += '\n';
    if (buffer.size() > 60000) ok = flush();
  }
  for (size_t t = 0; t + 2 < triangles.size() && ok; t += 3) {
    buffer += 'f';
    for (int k = 0; k < 3; ++k) {
      buffer += ' ';
      buffer += std::to_string(triangles[t + k] + 1);
    }
    buffer += '\n';
    if (buffer.size() > 60000) ok = flush();
  }
  ok = ok && flush();
  ok = (std::fclose(f) == 0) && ok;
  if (!ok) return Status(StatusCode::kIoError, "write to '" + path + "' failed");
  return Status::Ok();
}

}  // namespace dynapack::io
