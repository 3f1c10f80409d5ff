// Files of pieces (format 2.2): the whole file decodes as the one-piece
// file does, each piece decodes alone, pieces coded apart join into one
// file, threads change nothing, and damage is found.
#include <gtest/gtest.h>

#include <cstring>
#include <numeric>
#include <set>

#include "cell_structure.h"
#include "codec_helpers.h"
#include "container.h"
#include "field_case.h"
#include "format.h"
#include "partition.h"
#include "test_meshes.h"

namespace dynapack {
namespace {

using testing::AttributesOf;
using testing::EncodeField;
using testing::Field;
using testing::FieldSpecs;
using testing::MakeField;
using testing::SameCells;

// Every frame's positions and arrays of a decoder, for comparisons.
struct Decoded {
  std::vector<std::vector<double>> positions;
  std::vector<std::vector<std::vector<uint8_t>>> arrays;  // [frame][attribute]
};

Decoded DecodeAll(Decoder& d) {
  Decoded out;
  for (uint32_t f = 0; f < d.info().num_frames; ++f) {
    std::vector<double> xyz(3 * size_t(d.info().num_vertices));
    Status s = d.DecodeFrame(f, xyz.data());
    EXPECT_TRUE(s.ok()) << s.message();
    out.positions.push_back(xyz);
    std::vector<std::vector<uint8_t>> arrays;
    for (size_t a = 0; a < d.attributes().size(); ++a) {
      const AttributeSpec& spec = d.attributes()[a].spec;
      const uint64_t tuples = d.info().TuplesOf(spec.association);
      std::vector<uint8_t> values(tuples * spec.components * ValueTypeSize(spec.type));
      s = d.DecodeAttribute(f, a, values.data());
      EXPECT_TRUE(s.ok()) << s.message();
      arrays.push_back(values);
    }
    out.arrays.push_back(arrays);
  }
  return out;
}

std::vector<AttributeSpec> TolerantSpecs() {
  std::vector<AttributeSpec> specs = FieldSpecs();
  specs[0].tolerance = {Tolerance::Mode::kAbsolute, 0.01};
  specs[1].tolerance = {Tolerance::Mode::kRelative, 1e-3};
  specs[1].range = std::array<double, 2>{-0.2, 0.2};
  return specs;
}

TEST(Pieces, WholeFileDecodesAsTheOnePieceFile) {
  const Field f = MakeField(31, 23, 7);
  for (bool lossless : {false, true})
    for (uint32_t pieces : {2u, 3u, 8u}) {
      SCOPED_TRACE(std::to_string(pieces) + " pieces" + (lossless ? ", lossless" : ""));
      EncoderOptions options;
      options.lossless = lossless;
      options.keyframe_interval = 3;
      const std::vector<uint8_t> one = EncodeField(f, TolerantSpecs(), options);
      options.pieces = pieces;
      const std::vector<uint8_t> many = EncodeField(f, TolerantSpecs(), options);
      auto a = Decoder::OpenBuffer(one);
      auto b = Decoder::OpenBuffer(many);
      ASSERT_TRUE(a.ok() && b.ok()) << b.status().message();
      const FileInfo& info = b.value()->info();
      // Pieces with coded fields: the rate caps; and the velocity rule, as
      // the positions (lossless, or by default "auto") and the vector array
      // may drive each other.
      EXPECT_EQ(info.version_minor, format::kVersionMinor);
      EXPECT_EQ(a.value()->info().version_minor, format::kVersionMinor);
      EXPECT_EQ(info.num_pieces, pieces);
      EXPECT_GT(info.shared_points, 0u);
      EXPECT_EQ(info.num_vertices, f.mesh.num_points);
      EXPECT_EQ(info.num_triangles, a.value()->info().num_triangles);
      EXPECT_EQ(info.cell_kinds, a.value()->info().cell_kinds);
      EXPECT_EQ(info.num_cells, f.mesh.cells.num_cells());
      EXPECT_EQ(info.num_frames, 7u);
      EXPECT_EQ(info.lossless, lossless);
      EXPECT_EQ(b.value()->times(), a.value()->times());
      EXPECT_EQ(b.value()->triangles(), a.value()->triangles());
      EXPECT_TRUE(SameCells(b.value()->cells().polys, f.mesh.cells.polys));
      EXPECT_TRUE(SameCells(b.value()->cells().lines, f.mesh.cells.lines));
      EXPECT_TRUE(SameCells(b.value()->cells().verts, f.mesh.cells.verts));
      ASSERT_EQ(b.value()->attributes().size(), 4u);
      EXPECT_EQ(b.value()->attributes()[1].max_error, a.value()->attributes()[1].max_error);
      // One quantization for all pieces: the same values as the one-piece file.
      const Decoded da = DecodeAll(*a.value()), db = DecodeAll(*b.value());
      EXPECT_EQ(db.positions, da.positions);
      EXPECT_EQ(db.arrays, da.arrays);
      if (lossless) { EXPECT_EQ(db.positions, f.points); }
      auto loose = b.value()->DecodeLooseArrays(4);
      ASSERT_TRUE(loose.ok());
      ASSERT_EQ(loose.value().size(), 2u);
      EXPECT_EQ(loose.value()[0].strings, std::vector<std::string>{"heat run"});
      // Pieces of a hundred points cost bytes, but not without bound.
      EXPECT_LT(many.size(), one.size() * 3);
    }
}

TEST(Pieces, EachPieceDecodesAloneAndThePiecesCoverTheMesh) {
  const Field f = MakeField(40, 30, 5);
  EncoderOptions options;
  options.pieces = 4;
  const std::vector<uint8_t> bytes = EncodeField(f, TolerantSpecs(), options);
  auto d = Decoder::OpenBuffer(bytes);
  ASSERT_TRUE(d.ok()) << d.status().message();
  const Decoded whole = DecodeAll(*d.value());
  std::vector<int> cell_owner(f.mesh.cells.num_cells(), -1);
  std::set<uint32_t> points_seen;
  for (uint32_t k = 0; k < 4; ++k) {
    SCOPED_TRACE("piece " + std::to_string(k));
    const std::vector<uint32_t>& points = d.value()->PiecePoints(k);
    const std::vector<uint64_t>& cells = d.value()->PieceCells(k);
    // Balanced: each piece has about a quarter of the cells.
    EXPECT_GT(cells.size(), f.mesh.cells.num_cells() / 6);
    for (uint64_t c : cells) {
      EXPECT_EQ(cell_owner[c], -1);
      cell_owner[c] = int(k);
    }
    points_seen.insert(points.begin(), points.end());
    auto piece = d.value()->OpenPiece(k);
    ASSERT_TRUE(piece.ok()) << piece.status().message();
    ASSERT_EQ(piece.value()->info().num_vertices, points.size());
    const Decoded alone = DecodeAll(*piece.value());
    for (uint32_t frame : {0u, 3u, 4u}) {
      for (size_t i = 0; i < points.size(); ++i)
        for (int c = 0; c < 3; ++c)
          ASSERT_EQ(alone.positions[frame][3 * i + c], whole.positions[frame][3 * size_t(points[i]) + c]);
      // stress (float64 cells) and temperature (float32 points)
      for (size_t i = 0; i < cells.size(); ++i)
        ASSERT_EQ(0, std::memcmp(&alone.arrays[frame][3][8 * i], &whole.arrays[frame][3][8 * cells[i]], 8));
      for (size_t i = 0; i < points.size(); ++i)
        ASSERT_EQ(0, std::memcmp(&alone.arrays[frame][0][4 * i], &whole.arrays[frame][0][4 * size_t(points[i])], 4));
    }
  }
  for (int owner : cell_owner) EXPECT_GE(owner, 0);
  EXPECT_EQ(points_seen.size(), f.mesh.num_points);
  // A file without pieces is one piece.
  const std::vector<uint8_t> plain = EncodeField(f, TolerantSpecs(), EncoderOptions());
  auto p = Decoder::OpenBuffer(plain);
  ASSERT_TRUE(p.ok());
  EXPECT_EQ(p.value()->info().num_pieces, 1u);
  EXPECT_EQ(p.value()->PiecePoints(0).size(), f.mesh.num_points);
  EXPECT_EQ(p.value()->PieceCells(0).size(), f.mesh.cells.num_cells());
  EXPECT_FALSE(p.value()->OpenPiece(1).ok());
  auto again = p.value()->OpenPiece(0);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(DecodeAll(*again.value()).positions, DecodeAll(*p.value()).positions);
}

TEST(Pieces, ThreadsChangeNoByte) {
  const Field f = MakeField(30, 30, 4);
  EncoderOptions options;
  options.pieces = 5;
  options.threads = 1;
  const std::vector<uint8_t> one = EncodeField(f, FieldSpecs(), options);
  options.threads = 3;
  EXPECT_EQ(EncodeField(f, FieldSpecs(), options), one);
  DecoderOptions serial;
  serial.threads = 1;
  const Decoded reference = DecodeAll(*Decoder::OpenBuffer(one, serial).value());
  for (uint32_t threads : {2u, 4u}) {
    DecoderOptions d;
    d.threads = threads;
    auto a = Decoder::OpenBuffer(one, d);
    ASSERT_TRUE(a.ok());
    const Decoded got = DecodeAll(*a.value());
    EXPECT_EQ(got.positions, reference.positions);
    EXPECT_EQ(got.arrays, reference.arrays);
  }
}

// Four grids side by side, one component each.
Mesh FourGrids(std::vector<double>* positions) {
  Mesh mesh;
  for (int g = 0; g < 4; ++g) {
    const testing::TestMesh grid = testing::Grid(9, 7);
    const uint32_t base = mesh.num_vertices;
    for (uint32_t v : grid.mesh.triangles) mesh.triangles.push_back(base + v);
    mesh.num_vertices += grid.mesh.num_vertices;
    for (size_t i = 0; i < grid.positions.size(); ++i) positions->push_back(grid.positions[i] + (i % 3 == 0 ? 20.0 * g : 0));
  }
  return mesh;
}

TEST(Pieces, ComponentsStayWholeWhereTheBalanceAllows) {
  std::vector<double> rest;
  const Mesh mesh = FourGrids(&rest);
  Result<std::vector<PieceLayout>> layouts = PartitionCells(CellsOfTriangles(mesh.triangles), mesh.num_vertices, 4);
  ASSERT_TRUE(layouts.ok()) << layouts.status().message();
  const uint32_t per_grid = mesh.num_vertices / 4;
  for (const PieceLayout& piece : layouts.value()) {
    ASSERT_EQ(piece.points.size(), per_grid);  // one grid, whole
    EXPECT_EQ(piece.points.front() % per_grid, 0u);
  }
  // Through the Mesh API: the triangles come back as given.
  const std::vector<std::vector<double>> frames = testing::Wobble(rest, 6, 3);
  EncoderOptions options;
  options.pieces = 4;
  const std::vector<uint8_t> bytes = testing::EncodeFrames(mesh, frames, options);
  auto d = Decoder::OpenBuffer(bytes);
  ASSERT_TRUE(d.ok()) << d.status().message();
  EXPECT_EQ(d.value()->triangles(), mesh.triangles);
  EXPECT_EQ(d.value()->info().shared_points, 0u);
  std::vector<double> xyz(rest.size());
  for (uint32_t f = 0; f < frames.size(); ++f) {
    ASSERT_TRUE(d.value()->DecodeFrame(f, xyz.data()).ok());
    EXPECT_LE(testing::MaxError(xyz, frames[f]), d.value()->info().max_error * (1 + 1e-12));
  }
}

TEST(Pieces, RefusedOptions) {
  const Field f = MakeField(6, 5, 2);
  MemorySink sink;
  EncoderOptions options;
  options.pieces = 0;
  EXPECT_FALSE(Encoder::Open(&sink, f.mesh, FieldSpecs(), options).ok());
  options.pieces = kMaxPieces + 1;
  EXPECT_FALSE(Encoder::Open(&sink, f.mesh, FieldSpecs(), options).ok());
  options.pieces = uint32_t(f.mesh.cells.num_cells()) + 1;  // more pieces than cells
  auto e = Encoder::Open(&sink, f.mesh, FieldSpecs(), options);
  ASSERT_FALSE(e.ok());
  EXPECT_NE(e.status().message().find("at most one a cell"), std::string::npos) << e.status().message();
  // A piece coded apart needs the shared bounds.
  options.pieces = 1;
  auto p = PieceEncoder::Open(f.mesh, FieldSpecs(), options);
  ASSERT_FALSE(p.ok());
  EXPECT_NE(p.status().message().find("bounds"), std::string::npos);
  // Extra bytes per frame cannot go with pieces.
  options.pieces = 2;
  auto m = Encoder::Open(&sink, Mesh{f.mesh.num_points, {0, 1, 6, 1, 7, 6}}, options);
  ASSERT_TRUE(m.ok()) << m.status().message();
  std::vector<double> frame(3 * size_t(f.mesh.num_points), 0.0);
  for (size_t i = 0; i < frame.size(); ++i) frame[i] = double(i);
  EXPECT_FALSE(m.value()->PushFrame(frame.data(), 0.0, std::vector<uint8_t>{1, 2}).ok());
}

// Two "ranks", each with half a grid (the border row in both), coded apart
// and joined: the point numbering is rank 0's points then rank 1's.
TEST(Pieces, PiecesCodedApartJoinIntoOneFile) {
  const Field f = MakeField(12, 9, 4);
  const uint32_t nx = 12, rows = 9, low_rows = 5;  // rank 0: rows 0..4, rank 1: rows 4..8
  EncoderOptions options;
  Bounds box;
  box.min = {0, 0, -1};
  box.max = {1.1, 0.8, 1};
  options.bounds = box;
  std::vector<PolyMesh> meshes(2);
  std::vector<std::vector<uint32_t>> rows_of = {{0, 1, 2, 3, 4}, {4, 5, 6, 7, 8}};
  for (int r = 0; r < 2; ++r) {
    meshes[r].num_points = uint32_t(rows_of[r].size()) * nx;
    CellArray& quads = meshes[r].cells.polys;
    quads.offsets.push_back(0);
    for (uint32_t j = 0; j + 1 < rows_of[r].size(); ++j)
      for (uint32_t i = 0; i + 1 < nx; ++i) {
        quads.connectivity.insert(quads.connectivity.end(), {j * nx + i, j * nx + i + 1, (j + 1) * nx + i + 1, (j + 1) * nx + i});
        quads.offsets.push_back(quads.connectivity.size());
      }
  }
  AttributeSpec temperature = testing::SpecOf("temperature", Association::kPoint, ValueType::kFloat32, 1);
  std::vector<std::unique_ptr<PieceEncoder>> ranks;
  for (int r = 0; r < 2; ++r) {
    auto e = PieceEncoder::Open(meshes[r], {temperature}, options);
    ASSERT_TRUE(e.ok()) << e.status().message();
    ranks.push_back(e.take());
  }
  const uint32_t n0 = meshes[0].num_points, n1 = meshes[1].num_points;
  std::vector<PieceLayout> layouts(2);
  for (uint32_t v = 0; v < n0; ++v) layouts[0].points.push_back(v);
  for (uint32_t v = 0; v < n1; ++v) layouts[1].points.push_back(n0 + v);
  const uint64_t c0 = meshes[0].cells.num_cells(), c1 = meshes[1].cells.num_cells();
  for (uint64_t c = 0; c < c0; ++c) layouts[0].cells.push_back(c);
  for (uint64_t c = 0; c < c1; ++c) layouts[1].cells.push_back(c0 + c);
  MemorySink sink;
  auto w = PiecedFileWriter::Open(&sink, n0 + n1, {0, 0, c0 + c1, 0}, layouts);
  ASSERT_TRUE(w.ok()) << w.status().message();
  ASSERT_TRUE(w.value()->AddChunk(ChunkTag("APPX"), {7, 7}).ok());
  EXPECT_FALSE(w.value()->AddChunk(ChunkTag("PIEC"), {}).ok());
  std::vector<std::vector<double>> expected;
  for (uint32_t frame = 0; frame < 4; ++frame) {
    std::vector<std::vector<uint8_t>> bytes;
    std::vector<double> whole;
    for (int r = 0; r < 2; ++r) {
      std::vector<double> xyz;
      std::vector<float> t;
      for (uint32_t row : rows_of[r])
        for (uint32_t i = 0; i < nx; ++i) {
          const size_t g = size_t(row) * nx + i;
          xyz.insert(xyz.end(), {f.points[frame][3 * g], f.points[frame][3 * g + 1], f.points[frame][3 * g + 2]});
          t.push_back(f.temperature[frame][g]);
        }
      whole.insert(whole.end(), xyz.begin(), xyz.end());
      FrameAttributes a;
      a.values = {{t.data(), t.size()}};
      ASSERT_TRUE(ranks[r]->PushFrame(xyz.data(), 0.5 * frame, a).ok());
      bytes.push_back(ranks[r]->TakeBytes());
    }
    expected.push_back(whole);
    if (frame == 1) {  // pieces out of order, or a wrong time, are refused and change nothing
      std::vector<std::vector<uint8_t>> swapped = {bytes[1], bytes[0]};
      Status s = w.value()->AddFrame(0.5 * frame, {bytes[0]});
      EXPECT_FALSE(s.ok());
      s = w.value()->AddFrame(9.0, bytes);
      EXPECT_FALSE(s.ok());
    }
    Status s = w.value()->AddFrame(0.5 * frame, bytes);
    ASSERT_TRUE(s.ok()) << s.message();
  }
  ASSERT_TRUE(w.value()->Finish().ok());
  auto d = Decoder::OpenBuffer(sink.TakeBytes());
  ASSERT_TRUE(d.ok()) << d.status().message();
  EXPECT_EQ(d.value()->info().num_pieces, 2u);
  EXPECT_EQ(d.value()->info().num_vertices, n0 + n1);
  EXPECT_EQ(d.value()->info().shared_points, 0u);  // duplicated by the ranks, not by the codec
  ASSERT_NE(d.value()->Chunk(ChunkTag("APPX")), nullptr);
  std::vector<double> xyz(3 * size_t(n0 + n1));
  for (uint32_t frame = 0; frame < 4; ++frame) {
    ASSERT_TRUE(d.value()->DecodeFrame(frame, xyz.data()).ok());
    EXPECT_LE(testing::MaxError(xyz, expected[frame]), d.value()->info().max_error * (1 + 1e-12));
    // The border row, held by both ranks, decodes the same in both.
    for (uint32_t i = 0; i < nx; ++i)
      for (int c = 0; c < 3; ++c)
        EXPECT_EQ(xyz[3 * size_t((low_rows - 1) * nx + i) + c], xyz[3 * size_t(n0 + i) + c]);
  }
  (void)rows;
}

TEST(Pieces, LayoutsAndCodingMustAgree) {
  const Field f = MakeField(6, 5, 1);
  MemorySink sink;
  const uint64_t cells = f.mesh.cells.num_cells();
  std::vector<PieceLayout> one(1);
  for (uint32_t v = 0; v < f.mesh.num_points; ++v) one[0].points.push_back(v);
  for (uint64_t c = 0; c + 1 < cells; ++c) one[0].cells.push_back(c);  // one cell in no piece
  auto w = PiecedFileWriter::Open(&sink, f.mesh.num_points, {2, 1, cells - 3, 0}, one);
  ASSERT_FALSE(w.ok());
  EXPECT_NE(w.status().message().find("in no piece"), std::string::npos) << w.status().message();
  one[0].cells.push_back(cells - 1);
  std::vector<PieceLayout> two = {one[0], one[0]};  // every cell twice
  EXPECT_FALSE(PiecedFileWriter::Open(&sink, f.mesh.num_points, {2, 1, cells - 3, 0}, two).ok());
  // Pieces with other bounds would not decode alike: refused.
  EncoderOptions a, b;
  Bounds box;
  box.max = {1, 1, 1};
  a.bounds = box;
  box.max = {2, 1, 1};
  b.bounds = box;
  auto pa = PieceEncoder::Open(f.mesh, {}, a), pb = PieceEncoder::Open(f.mesh, {}, b);
  ASSERT_TRUE(pa.ok() && pb.ok());
  std::vector<PieceLayout> halves(2, one[0]);
  halves[0].cells = {0, 1, 2};
  halves[1].cells.erase(halves[1].cells.begin(), halves[1].cells.begin() + 3);
  auto w2 = PiecedFileWriter::Open(&sink, f.mesh.num_points, {2, 1, cells - 3, 0}, halves);
  ASSERT_TRUE(w2.ok()) << w2.status().message();
  FrameAttributes none;
  ASSERT_TRUE(pa.value()->PushFrame(f.points[0].data(), 0, none).ok());
  ASSERT_TRUE(pb.value()->PushFrame(f.points[0].data(), 0, none).ok());
  Status s = w2.value()->AddFrame(0, {pa.value()->TakeBytes(), pb.value()->TakeBytes()});
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("other options"), std::string::npos) << s.message();
}

TEST(Pieces, AFileWhoseWriterStoppedKeepsItsWholeFramesAndDamageIsFound) {
  const Field f = MakeField(20, 20, 6);
  EncoderOptions options;
  options.pieces = 3;
  const std::vector<uint8_t> bytes = EncodeField(f, TolerantSpecs(), options);
  auto whole = Decoder::OpenBuffer(bytes);
  ASSERT_TRUE(whole.ok());
  const Decoded all = DecodeAll(*whole.value());
  // Cut inside frame 4's second piece: the index and trailer are gone.
  const std::vector<uint8_t> cut(bytes.begin(), bytes.begin() + bytes.size() * 4 / 5);
  auto early = Decoder::OpenBuffer(cut);
  ASSERT_TRUE(early.ok()) << early.status().message();
  EXPECT_FALSE(early.value()->info().complete);
  const uint32_t kept = early.value()->info().num_frames;
  EXPECT_GE(kept, 3u);
  EXPECT_LT(kept, 6u);
  const Decoded got = DecodeAll(*early.value());
  for (uint32_t fr = 0; fr < kept; ++fr) EXPECT_EQ(got.positions[fr], all.positions[fr]);
  // A byte of a frame changed: refused when decoded, salvaged before it.
  std::vector<uint8_t> bad = bytes;
  bad[bytes.size() * 3 / 5] ^= 0x5a;
  auto refused = Decoder::OpenBuffer(bad);
  bool failed = !refused.ok();
  if (!failed) failed = !refused.value()->Verify().ok();
  EXPECT_TRUE(failed);
  DecoderOptions salvage;
  salvage.salvage = true;
  auto salvaged = Decoder::OpenBuffer(bad, salvage);
  ASSERT_TRUE(salvaged.ok()) << salvaged.status().message();
  EXPECT_FALSE(salvaged.value()->info().damage.empty());
  EXPECT_LT(salvaged.value()->info().num_frames, 6u);
  EXPECT_TRUE(salvaged.value()->Verify().ok());
}

// A file of pieces shows a piece's number runs and order contexts in its
// HEAD even when piece 0's layout has none (walk order); elsewhere they need
// an input-order layout.
TEST(Pieces, NumberRunsOfAnyPieceShowInTheFilesHeader) {
  FileHeader h;
  h.step = 1;
  h.required_features = format::kFeatureNumberRuns | format::kFeaturePieces;
  EXPECT_TRUE(FileHeader::Parse(h.Serialize()).ok());
  h.required_features = format::kFeatureNumberRuns;
  EXPECT_FALSE(FileHeader::Parse(h.Serialize()).ok());
  h.required_features = format::kFeatureNumberRuns | format::kFeatureAdjacentFaceOrder;
  EXPECT_TRUE(FileHeader::Parse(h.Serialize()).ok());
  // Order contexts (2.4) likewise.
  h.required_features = format::kFeatureOrderContexts;
  EXPECT_FALSE(FileHeader::Parse(h.Serialize()).ok());
  h.required_features = format::kFeatureOrderContexts | format::kFeaturePieces;
  EXPECT_TRUE(FileHeader::Parse(h.Serialize()).ok());
  h.required_features = format::kFeatureOrderContexts | format::kFeatureInputOrderMaps;
  EXPECT_TRUE(FileHeader::Parse(h.Serialize()).ok());
}

// Damage that the CRCs cannot see never crashes the decoder.
TEST(Pieces, DamageBehindValidCrcsIsAnErrorOrDecodes) {
  const Field f = MakeField(9, 8, 3);
  EncoderOptions options;
  options.pieces = 2;
  const std::vector<uint8_t> bytes = EncodeField(f, TolerantSpecs(), options);
  int tries = 0;
  testing::CountDamageBehindCrcs(bytes, 6, 11, [](const std::vector<uint8_t>& bad) {
    auto d = Decoder::OpenBuffer(bad);
    if (!d.ok()) return false;
    std::vector<double> xyz(3 * size_t(d.value()->info().num_vertices));
    for (uint32_t fr = 0; fr < d.value()->info().num_frames; ++fr)
      if (!d.value()->DecodeFrame(fr, xyz.data()).ok()) return false;
    return true;
  }, &tries);
  EXPECT_GT(tries, 20);
}

}  // namespace
}  // namespace dynapack
