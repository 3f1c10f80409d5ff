// The bitstream's constants, in one place for the writer and the reader.
// docs/FORMAT.md specifies what they mean.
#ifndef DYNAPACK_FORMAT_H_
#define DYNAPACK_FORMAT_H_

#include <dynapack/dynapack.h>

#include <cstdint>

namespace dynapack::format {

// PNG-style: a non-ASCII first byte and CR LF / SUB / LF catch text-mode
// mangling of the file.
constexpr uint8_t kMagic[8] = {0x89, 'D', 'P', 'K', '\r', '\n', 0x1a, '\n'};
constexpr uint16_t kVersionMajor = 2;  // what this writer writes
constexpr uint16_t kVersionMinor = 14;  // readers accept any minor
// A file says the oldest minor that has what it uses: 2.1, 2.2 with
// pieces (kFeaturePieces), 2.3 with number runs (kFeatureNumberRuns), 2.4
// with order contexts (kFeatureOrderContexts), 2.5 with the neighbour
// contexts of attribute residuals (kFeatureNeighbourContexts), 2.6 with the
// attributes' Replica rule (kFeatureReplicaRule), 2.7 with the attributes'
// rate caps and component contexts (kFeatureRateCaps), 2.8 with the
// velocity rule (kFeatureVelocityRule), 2.9 with still blocks
// (kFeatureStillBlocks), 2.10 with compact frames (kFeatureCompactFrames),
// 2.11 with the trend rule (kFeatureTrendRule), 2.12 with value tables
// (kFeatureValueTables), 2.13 with lean frames (kFeatureLeanFrames), 2.14
// with the kinematic rule (kFeatureKinematicRule).
constexpr uint16_t kVersionMinorBase = 1;
constexpr uint16_t kVersionMinorPieces = 2;
constexpr uint16_t kVersionMinorNumberRuns = 3;
constexpr uint16_t kVersionMinorOrderContexts = 4;
constexpr uint16_t kVersionMinorNeighbourContexts = 5;
constexpr uint16_t kVersionMinorReplicaRule = 6;
constexpr uint16_t kVersionMinorRateCaps = 7;
constexpr uint16_t kVersionMinorVelocityRule = 8;
constexpr uint16_t kVersionMinorStillBlocks = 9;
constexpr uint16_t kVersionMinorCompactFrames = 10;
constexpr uint16_t kVersionMinorTrendRule = 11;
constexpr uint16_t kVersionMinorValueTables = 12;
constexpr uint16_t kVersionMinorLeanFrames = 13;
constexpr uint16_t kVersionMinorKinematicRule = 14;
// Files of major 1 are read too: their frames are on the 1.0 range coder
// (Core/src/frame_codec_v1.cc).
constexpr uint16_t kVersionMajorRangeCodedFrames = 1;
constexpr size_t kPreambleBytes = 8 + 2 + 2 + 4;  // magic, versions, reserved

// Chunk: tag u32, payload length u32, payload, CRC32 of tag+length+payload.
constexpr size_t kChunkHeaderBytes = 8;
constexpr size_t kChunkOverheadBytes = 12;
constexpr uint32_t kMaxChunkPayload = 0x7fffffffu;

constexpr uint32_t kTagHeader = ChunkTag("HEAD");
constexpr uint32_t kTagConnectivity = ChunkTag("CONN");
constexpr uint32_t kTagFrame = ChunkTag("FRAM");
constexpr uint32_t kTagIndex = ChunkTag("INDX");
constexpr uint32_t kTagTrailer = ChunkTag("TAIL");
// 2.1: the coded attributes (kFeatureAttributes) and the cells (kFeatureCells).
constexpr uint32_t kTagAttributes = ChunkTag("ATTR");
constexpr uint32_t kTagCells = ChunkTag("CELS");
// 2.2, files of pieces: the piece table, each piece's own chunks before
// its first frame, and the index of every piece's frames.
constexpr uint32_t kTagPieces = ChunkTag("PIEC");
constexpr uint32_t kTagPieceHeader = ChunkTag("PHDR");
constexpr uint32_t kTagPieceIndex = ChunkTag("PIDX");
// What format 2.0's VTK writer stored its cells in: still read.
constexpr uint32_t kTagLegacyCells = ChunkTag("CELL");

// Trailer payload: offset of the INDX chunk (u64) and this end marker.
constexpr uint8_t kTrailerMarker[8] = {'D', 'P', 'K', 'I', 'N', 'D', 'E', 'X'};
constexpr size_t kTrailerPayloadBytes = 16;
constexpr size_t kTrailerChunkBytes = kChunkOverheadBytes + kTrailerPayloadBytes;

// HEAD.required_features: bits a reader must understand; a reader refuses a
// file with a bit it does not know.
// Frames may be predicted from an older frame than the one just before
// (FRAM flag kFrameFlagReference); HEAD then carries the reference window.
constexpr uint32_t kFeatureReferences = 1;
// CONN codes vertex numbers and rotations in the input's triangle order.
constexpr uint32_t kFeatureInputOrderMaps = 2;
// 2.1: an ATTR chunk, and every FRAM ends with an attribute section.
constexpr uint32_t kFeatureAttributes = 4;
// 2.1: positions bit-exact, coded as attribute 0 of each attribute section.
constexpr uint32_t kFeatureLosslessPositions = 8;
// 2.1: a CELS chunk gives the cells back from the triangles.
constexpr uint32_t kFeatureCells = 16;
// 2.1: CONN codes the triangles' order in the input's order by adjacency
// (MapLayout::kAdjacentFaces), the vertex numbers as with bit 1.
constexpr uint32_t kFeatureAdjacentFaceOrder = 32;
// 2.1: the quantized positions coded as attribute 0 of each attribute
// section (HEAD predictor 4, "auto"; needs bit 2, excludes bit 3).
constexpr uint32_t kFeatureAutoPositions = 64;
// 2.2: the file is made of pieces coded on their own (PIEC, PHDR, PIDX);
// HEAD's other fields then describe the pieces', which each have their own.
constexpr uint32_t kFeaturePieces = 128;
// 2.3: CONN codes the vertex numbers of bits 1 and 5 by runs (cursors).
constexpr uint32_t kFeatureNumberRuns = 256;
// 2.4: CONN codes the triangle order of bit 5 and the rotations of bits 1
// and 5 with order contexts, and bit 5's escaped triangles by rings.
constexpr uint32_t kFeatureOrderContexts = 512;
// 2.5: the attribute codec codes a large residual's length in the context of
// its neighbours' lengths too, and its sign as an adaptive symbol in the
// context of their signs (docs/FORMAT.md, attribute residuals).
constexpr uint32_t kFeatureNeighbourContexts = 1024;
// 2.5: lossless float attributes may be predicted by the ratio rule
// (attribute predictor 5, Core/src/ratio_rule.h).
constexpr uint32_t kFeatureRatioRule = 2048;
// 2.6: three-component attributes (the positions of the attribute section
// among them) may be predicted by the Replica rule (attribute predictor 6,
// Core/src/replica_rule.h).
constexpr uint32_t kFeatureReplicaRule = 4096;
// 2.7: each coded attribute of a frame names the finest rate its models may
// adapt at (5, 6 or 7: steady fields gain from slow adaptation, changing
// ones from fast); the residual models of components after the first are
// chosen by the class of the element's previous component too, and the
// high models by wider classes of the element and its neighbours
// (docs/FORMAT.md, attribute residuals).
constexpr uint32_t kFeatureRateCaps = 8192;
// The rate caps a frame may name; before 2.7 every model's was the base.
constexpr uint8_t kBaseRateCap = 5;
constexpr uint8_t kFinestRateCap = 7;
// 2.8: a three-component point attribute coded on integers (the "auto"
// positions, a quantized vector) may be predicted by the velocity rule
// (attribute predictor 7, Core/src/velocity_rule.h): its value in the
// reference frame plus a weight times another three-component point
// attribute's values there. Solvers write velocities beside positions.
constexpr uint32_t kFeatureVelocityRule = 16384;
// 2.9: each component of each block of kStillBlockElements elements (in
// coding order) starts with a binary symbol that says whether all its
// residuals are zero; a still block codes nothing more. A field that
// changes in a region only (heat near its source, a flow around a body)
// then costs next to nothing where it holds still, in bytes and in
// decoding time.
constexpr uint32_t kFeatureStillBlocks = 32768;
constexpr uint32_t kStillBlockElements = 16;
// 2.10: a frame's stream sizes are varints, and a loose array the same as
// in an earlier frame names that frame's entry instead of describing
// itself again. A frame of a small mesh then carries a few bytes of
// framing where it carried tens (the solver results of a few hundred
// points, a handful of arrays and field data, the issue measured).
constexpr uint32_t kFeatureCompactFrames = 65536;
// 2.10: an attribute frame of fewer values (components x elements) is coded
// on one stream. A stream costs its 8-byte state, a few percent of so small
// a frame, where decoding on parallel chains gains nothing worth it.
constexpr uint64_t kSingleStreamValues = 4096;
// 2.11: any coded attribute may be predicted by the trend rule (attribute
// predictor 7 naming the attribute itself as its source): its value in the
// reference frame plus a weight times its change from the frame before
// that one to the reference, v' + W (v' - v''). What a solver integrates
// in small time steps goes on the way it went (a temperature relaxing, a
// surface swinging), which neither its neighbours nor v' alone tell.
constexpr uint32_t kFeatureTrendRule = 131072;
// 2.12: an attribute frame coded without a reference may be stored on a
// value table: its distinct values sorted, and each value as its rank there,
// coded by the space rule. Meshes whose coordinates repeat (a subdivided
// sphere, a grid, an extruded or mirrored part) and fields of a few levels
// have few distinct values, spread far apart in their integers; their ranks
// are close together, and neighbours' ranks predict each other as well as
// the values do.
constexpr uint32_t kFeatureValueTables = 262144;
// 2.13: the attributes of a frame that are coded on one stream each (fewer
// than kSingleStreamValues values) share one stream, and an attribute's
// storage, predictor and rate cap take one byte. A frame of a mesh of a few
// hundred points spent some 10 bytes an attribute on a stream's state and
// size, and 3 on that head: a tenth of such a frame at a tolerance.
constexpr uint32_t kFeatureLeanFrames = 524288;
// 2.14 (needs kFeatureLeanFrames): predictor 7 may read its source in the
// frame being decoded too, v(i) ~ v'(i) + W u'(i) + W_now u(i): a point
// moves by its velocity over the frame interval, of which a solver writes
// the velocity at both ends. The source then decodes first (see
// AttributeSection and FORMAT.md, "the kinematic rule").
constexpr uint32_t kFeatureKinematicRule = 1048576;
// The attribute coding features, which need attributes.
constexpr uint32_t kAttributeCodingFeatures = kFeatureNeighbourContexts | kFeatureRatioRule | kFeatureReplicaRule |
                                              kFeatureRateCaps | kFeatureVelocityRule | kFeatureStillBlocks |
                                              kFeatureCompactFrames | kFeatureTrendRule |
                                              kFeatureValueTables | kFeatureLeanFrames | kFeatureKinematicRule;
// The features of CONN's input-order layouts.
constexpr uint32_t kConnectivityCodingFeatures = kFeatureNumberRuns | kFeatureOrderContexts;
// The coding features a file of pieces shows in its HEAD when any piece
// uses them, so that a reader without one refuses the file at once.
constexpr uint32_t kPieceCodingFeatures = kConnectivityCodingFeatures | kAttributeCodingFeatures;
constexpr uint32_t kKnownRequiredFeatures = kFeatureReferences | kFeatureInputOrderMaps |
                                            kFeatureAttributes | kFeatureLosslessPositions |
                                            kFeatureCells | kFeatureAdjacentFaceOrder |
                                            kFeatureAutoPositions | kFeaturePieces | kFeatureNumberRuns |
                                            kFeatureOrderContexts | kAttributeCodingFeatures;
// The most frames back a reference may reach: encoder and decoder hold this
// many frames plus the one being coded.
constexpr uint32_t kMaxReferenceWindow = dynapack::kMaxReferenceWindow;

// FRAM.flags
constexpr uint8_t kFrameFlagKeyframe = 1;
// The frame's quantized positions equal an earlier coded frame's: its one
// stream holds that frame's index (u32). The next frame starts fresh models.
constexpr uint8_t kFrameFlagCopy = 2;
constexpr uint32_t kNotACopy = 0xffffffffu;
// Predicted from the frame named by a u32 after the flags (older than the
// frame just before, which is the reference otherwise). kFeatureReferences.
constexpr uint8_t kFrameFlagReference = 4;
// How many copies deep a seek may follow (a copy's source may sit after
// another copy): a bound against hostile files, far above real ones.
constexpr int kMaxCopyDepth = 256;

// Limits that keep a hostile file from asking for absurd allocations.
constexpr uint32_t kMaxVertices = 1u << 28;
constexpr uint32_t kMaxTriangles = 1u << 28;
constexpr uint32_t kMaxFrames = 1u << 28;
constexpr int kMaxBits = dynapack::kMaxBits;
constexpr uint32_t kMaxComponents = 4096;
// |quantized coordinate| stays below this (FORMAT.md); 1.0's exact residuals
// relied on it, 2.0's residuals modulo 2^32 need no bound.
constexpr int64_t kMaxQuantized = int64_t(1) << 30;

}  // namespace dynapack::format

#endif  // DYNAPACK_FORMAT_H_
