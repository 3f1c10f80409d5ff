// Writes the seed corpus of every fuzz target into OUT/<target>/, from the
// golden files of Testing/Data (so the seeds follow the format as it is):
//   decoder       the golden files, 1.0, 2.0, 2.1 and 2.2;
//   cells         each golden file's triangles and CELS payload (or its
//                 cells as a CELS payload), and one in the legacy layout;
//   array_chunks  the ATTR payloads, every frame's attribute section, and
//                 format 2.0 VTK arrays written as FORMAT.md has them;
//   obj           each golden file's first frame written as OBJ, and a
//                 hand-written file with OBJ's other forms;
//   roundtrip     a few fixed inputs, one per option flag.
// Usage: dynapack_fuzz_seeds OUT
#include <dynapack/dynapack.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include "bytes.h"
#include "cell_structure.h"
#include "chunk_file.h"
#include "container.h"
#include "format.h"
#include "frame_files.h"

namespace fs = std::filesystem;

namespace dynapack::fuzz {
namespace {

std::vector<uint8_t> ReadFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<uint8_t>((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void WriteSeed(const fs::path& folder, const std::string& name, const std::vector<uint8_t>& bytes) {
  fs::create_directories(folder);
  std::ofstream(folder / name, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), long(bytes.size()));
}

const Chunk* FindChunk(const ChunkFile& file, uint32_t tag) {
  for (const Chunk& c : file.chunks)
    if (c.tag == tag) return &c;
  return nullptr;
}

// cells_fuzzer.cc's first kind: mode, points - 1, triangle count, ids, payload.
std::vector<uint8_t> CellsSeed(bool legacy, const Decoder& d, const std::vector<uint8_t>& payload) {
  std::vector<uint8_t> out;
  ByteWriter w(&out);
  w.U8(legacy ? 1 : 0);
  w.U16(uint16_t(d.info().num_vertices - 1));
  w.U16(uint16_t(d.info().num_triangles));
  for (uint32_t v : d.triangles()) w.U16(uint16_t(v));
  w.Bytes(payload.data(), payload.size());
  return out;
}

void GoldenSeeds(const fs::path& path, const fs::path& out) {
  const std::vector<uint8_t> bytes = ReadFile(path);
  const std::string name = path.parent_path().filename().string() + "-" + path.stem().string();
  WriteSeed(out / "decoder", name + ".dpk", bytes);
  Result<std::unique_ptr<Decoder>> opened = Decoder::OpenBuffer(bytes);
  const std::optional<ChunkFile> file = SplitChunks(bytes.data(), bytes.size());
  if (!opened.ok() || !file) {
    std::fprintf(stderr, "%s: %s\n", path.c_str(), opened.status().message().c_str());
    std::exit(1);
  }
  Decoder& d = *opened.value();
  if (d.info().num_vertices <= 65536 && d.info().num_triangles < 65536) {
    const Chunk* cels = FindChunk(*file, format::kTagCells);
    WriteSeed(out / "cells", name, CellsSeed(false, d, cels ? cels->payload : SerializeCells(d.cells())));
    // A file of triangles: no cell lists, where both layouts agree.
    std::vector<uint8_t> legacy = {1};
    const std::vector<uint8_t> fans = SerializeCells(CellsOfTriangles(d.triangles()));
    legacy.insert(legacy.end(), fans.begin(), fans.end());
    WriteSeed(out / "cells", name + "-legacy", CellsSeed(true, d, legacy));
  }
  if (const Chunk* attr = FindChunk(*file, format::kTagAttributes)) {
    std::vector<uint8_t> seed = {0};
    seed.insert(seed.end(), attr->payload.begin(), attr->payload.end());
    WriteSeed(out / "array_chunks", name + "-table", seed);
    const Chunk* head = FindChunk(*file, format::kTagHeader);
    Result<FileHeader> header = head ? FileHeader::Parse(head->payload) : Result<FileHeader>(Status(StatusCode::kCorruptData, "no HEAD"));
    const bool compact = header.ok() && (header.value().required_features & format::kFeatureCompactFrames);
    int frame = 0;
    for (const Chunk& c : file->chunks) {
      if (c.tag != format::kTagFrame) continue;
      Result<FrameChunk> f = FrameChunk::Parse(c.payload, true, compact);
      if (!f.ok()) continue;
      // The fuzzer takes the file's features from the frame byte's low bits.
      const uint32_t features = header.ok() ? header.value().required_features : 0;
      // Its high bits at or past the frame's number, so that its loose
      // arrays' references to earlier frames stay earlier.
      const uint32_t high = std::min<uint32_t>((f.value().index + 63) & ~63u, 192);
      const uint8_t frame_byte = uint8_t(high | (features & format::kFeatureRateCaps ? 1 : 0) |
                                         (features & format::kFeatureVelocityRule ? 2 : 0) | (compact ? 4 : 0) |
                                         (features & format::kFeatureTrendRule ? 8 : 0) |
                                         (features & format::kFeatureValueTables ? 16 : 0) |
                                         (features & format::kFeatureLeanFrames ? 32 : 0));
      std::vector<uint8_t> section = {1, frame_byte};
      section.insert(section.end(), f.value().attributes.data, f.value().attributes.data + f.value().attributes.size);
      WriteSeed(out / "array_chunks", name + "-section-" + std::to_string(frame++), section);
    }
  }
  std::vector<double> xyz(3ull * d.info().num_vertices);
  if (d.info().num_frames && d.DecodeFrame(0, xyz.data()).ok()) {
    const fs::path obj = out / "obj" / (name + ".obj");
    fs::create_directories(obj.parent_path());
    io::WriteObj(obj.string(), xyz.data(), d.info().num_vertices, d.triangles());
  }
}

// Format 2.0's VTK arrays (FORMAT.md, Compatibility): frame 0 with a float
// point array and an int field array, a later frame that refers to the
// first and stores the second. The fuzzer's layout: u16 frame 0's length,
// frame 0, the later frame.
std::vector<uint8_t> LegacyArraysSeed() {
  auto array = [](ByteWriter& w, uint8_t association, uint8_t storage, const char* name, uint64_t vtk_type,
                  uint64_t tuples, size_t value_bytes) {
    w.U8(association);
    w.U8(storage);
    w.VarU64(1);
    w.Bytes(name, 1);
    w.U8(1);  // role + 1
    w.VarU64(vtk_type);
    w.VarU64(1);  // components
    w.VarU64(tuples);
    for (size_t i = 0; storage == 0 && i < value_bytes; ++i) w.U8(uint8_t(i * 37));
  };
  std::vector<uint8_t> zero, later;
  ByteWriter z(&zero), l(&later);
  z.U8(1);
  z.VarU64(2);
  array(z, 0, 0, "T", 10, 3, 12);  // float32
  array(z, 2, 0, "N", 6, 1, 4);    // int32
  l.U8(1);
  l.VarU64(2);
  array(l, 0, 1, "T", 10, 3, 0);
  array(l, 2, 0, "N", 6, 1, 4);
  std::vector<uint8_t> seed = {2, uint8_t(zero.size()), uint8_t(zero.size() >> 8)};
  seed.insert(seed.end(), zero.begin(), zero.end());
  seed.insert(seed.end(), later.begin(), later.end());
  return seed;
}

constexpr char kObjForms[] =
    "# OBJ's other forms: comments, normals and texture coordinates, slashes,\r\n"
    "# negative indices, polygons, tabs, CRLF, a last line without LF\r\n"
    "o thing\r\n"
    "v 0 0 0\r\n"
    "v 1.5e0 0 0\n"
    "v\t1 1 0\n"
    "v 0 1 -0.0\n"
    "vt 0 0\n"
    "vn 0 0 1\n"
    "f 1/1/1 2/1/1 3/1/1 4/1/1\n"
    "f -4//1 -2//1 -1//1\n"
    "  f\t1 3 2";

}  // namespace
}  // namespace dynapack::fuzz

int main(int argc, char** argv) {
  using namespace dynapack::fuzz;
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUT\n", argv[0]);
    return 2;
  }
  const fs::path out(argv[1]), data = fs::path(DYNAPACK_SOURCE_DIR) / "Testing" / "Data";
  for (const fs::path& folder : {data, data / "v1.0", data / "v2.0", data / "v2.1", data / "v2.2"})
    for (const fs::directory_entry& e : fs::directory_iterator(folder))
      if (e.path().extension() == ".dpk") GoldenSeeds(e.path(), out);
  WriteSeed(out / "array_chunks", "legacy-arrays", LegacyArraysSeed());
  WriteSeed(out / "obj", "forms.obj", std::vector<uint8_t>(kObjForms, kObjForms + sizeof kObjForms - 1));
  std::minstd_rand rng(1);
  for (int flags = 0; flags < 64; flags += 3) {
    std::vector<uint8_t> seed = {uint8_t(flags)};
    for (int i = 0; i < 600; ++i) seed.push_back(uint8_t(rng()));
    WriteSeed(out / "roundtrip", "flags-" + std::to_string(flags), seed);
  }
  return 0;
}
