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

}  // namespace

Result<MeshFrame> ReadObj(const std::string& path, bool want_triangles) {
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
  std::vector<int64_t> polygon;
  auto fail = [&](const std::string& why) {
    return Status(StatusCode::kInvalidArgument,
                  "'" + path + "' line " + std::to_string(line) + ": " + why);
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
    } else if (want_triangles && eol - q >= 2 && q[0] == 'f' && (q[1] == ' ' || q[1] == '\t')) {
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
        polygon.push_back(resolved);
        q = next;
      }
      if (polygon.size() < 3) return fail("face with fewer than 3 vertices");
      for (size_t k = 1; k + 1 < polygon.size(); ++k)
        for (int64_t v : {polygon[0], polygon[k], polygon[k + 1]})
          frame.triangles.push_back(uint32_t(v));
    }
    p = eol + 1;
  }
  for (size_t t = 0; t < frame.triangles.size(); ++t)
    if (frame.triangles[t] >= frame.num_vertices())
      return Status(StatusCode::kInvalidArgument,
                    "'" + path + "': face " + std::to_string(t / 3) + " uses vertex " +
                        std::to_string(frame.triangles[t] + 1) + " but the file has " +
                        std::to_string(frame.num_vertices()));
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
