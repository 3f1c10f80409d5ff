// Google Draco, one mesh per frame (connectivity repeated in every frame, as
// a Draco user storing an animation gets), Edgebreaker at its best
// compression setting, positions quantized at the same bits in the same
// sequence box as Dynapack. Edgebreaker renumbers the vertices; a player does
// not care, but the error must be measured vertex against vertex, so the
// renumbering is read once (it depends on connectivity only) from a probe
// frame, checked on the real frame 0, and undone after decoding.
#include <draco/compression/decode.h>
#include <draco/compression/encode.h>
#include <draco/mesh/mesh.h>

#include <cmath>

#include "codecs.h"
#include "quantization_grid.h"

namespace dynapack::bench {
namespace {

// -cl 10 of draco_encoder: speed 0 for both encoder and decoder.
constexpr int kBestCompressionSpeed = 0;

class DracoCodec : public Codec {
 public:
  DracoCodec(int bits, const Bounds& sequence_bounds)
      : bits_(bits), grid_(QuantizationGrid::ForBits(sequence_bounds, bits)) {
    for (int k = 0; k < 3; ++k) {
      origin_[k] = float(sequence_bounds.min[k]);
      range_ = std::max(range_, float(sequence_bounds.max[k] - sequence_bounds.min[k]));
    }
  }
  std::string method() const override { return "draco"; }
  std::string setting() const override {
    return std::to_string(bits_) + " bits, edgebreaker cl10";
  }
  bool lossy() const override { return true; }

  Status Prepare(const BenchAnimation& animation) override {
    if (bits_ < 1 || bits_ > 30) return Status(StatusCode::kUnsupported, "draco: 1..30 bits");
    // A probe frame whose quantized positions spell each vertex's number in
    // base 2^bits, coded with the same options but a box where the step is 1.
    // (An extra id attribute would be simpler, but it changes Draco's order.)
    const uint32_t levels = 1u << std::min(bits_, 10);
    if (uint64_t(levels) * levels * levels < animation.num_vertices)
      return Status(StatusCode::kUnsupported, "draco: too few bits to number the vertices");
    std::vector<float> probe(size_t(3) * animation.num_vertices);
    for (uint32_t i = 0; i < animation.num_vertices; ++i) {
      probe[3 * i + 0] = float(i % levels);
      probe[3 * i + 1] = float(i / levels % levels);
      probe[3 * i + 2] = float(i / levels / levels);
    }
    std::unique_ptr<draco::Mesh> probe_mesh = MakeMesh(animation);
    SetPositions(probe.data(), probe_mesh.get());
    const float probe_origin[3] = {0, 0, 0};
    draco::EncoderBuffer buffer;
    Status status = EncodeMesh(*probe_mesh, probe_origin, float((1u << bits_) - 1), &buffer);
    if (!status.ok()) return status;
    draco::DecoderBuffer in;
    in.Init(buffer.data(), buffer.size());
    draco::Decoder decoder;
    auto decoded = decoder.DecodeMeshFromBuffer(&in);
    if (!decoded.ok()) return Status(StatusCode::kCorruptData, decoded.status().error_msg_string());
    const draco::Mesh& mesh = *decoded.value();
    const draco::PointAttribute* positions =
        mesh.GetNamedAttribute(draco::GeometryAttribute::POSITION);
    // Edgebreaker may split non-manifold vertices: several decoded points can
    // carry one original number.
    original_of_point_.assign(mesh.num_points(), 0);
    std::vector<bool> seen(animation.num_vertices, false);
    for (uint32_t p = 0; p < mesh.num_points(); ++p) {
      float digits[3];
      positions->ConvertValue<float>(positions->mapped_index(draco::PointIndex(p)), 3, digits);
      const uint64_t id = uint64_t(std::lround(digits[0])) +
                          levels * (uint64_t(std::lround(digits[1])) +
                                    levels * uint64_t(std::lround(digits[2])));
      if (id >= animation.num_vertices) return Status(StatusCode::kCorruptData, "draco: bad id");
      original_of_point_[p] = uint32_t(id);
      seen[id] = true;
    }
    for (uint32_t i = 0; i < animation.num_vertices; ++i)
      if (!seen[i])
        return Status(StatusCode::kUnsupported,
                      "draco drops vertex " + std::to_string(i) + " (no triangle uses it)");

    // The numbering must not depend on the positions: check that the real
    // frame 0 lands within the quantization bound, vertex by vertex.
    Encoded frame0;
    BenchAnimation first = FirstFrameOnly(animation);
    status = Encode(first, &frame0);
    if (!status.ok()) return status;
    std::vector<float> xyz(first.coordinates());
    status = Decode(DecodeShape{first.num_vertices, 1, &first.triangles}, frame0, xyz.data());
    if (!status.ok()) return status;
    const double allowed = grid_.max_error() * 1.001 + 1e-6 * (std::fabs(range_) + 1);
    for (size_t j = 0; j < xyz.size(); ++j)
      if (std::fabs(xyz[j] - animation.frames[0][j]) > allowed)
        return Status(StatusCode::kUnsupported,
                      "draco's vertex order depends on the positions; cannot match "
                      "vertices");
    return Status::Ok();
  }

  Status Encode(const BenchAnimation& animation, Encoded* out) override {
    out->buffers.clear();
    out->files.clear();
    std::unique_ptr<draco::Mesh> mesh = MakeMesh(animation);
    for (uint32_t f = 0; f < animation.num_frames; ++f) {
      SetPositions(animation.frame32(f), mesh.get());
      draco::EncoderBuffer buffer;
      Status status = EncodeMesh(*mesh, origin_, range_, &buffer);
      if (!status.ok()) return status;
      const uint8_t* bytes = reinterpret_cast<const uint8_t*>(buffer.data());
      out->buffers.emplace_back(bytes, bytes + buffer.size());
    }
    return Status::Ok();
  }

  Status Decode(const DecodeShape& shape, const Encoded& in, float* xyz) override {
    if (in.buffers.size() != shape.num_frames)
      return Status(StatusCode::kCorruptData, "draco: one buffer per frame expected");
    draco::Decoder decoder;
    for (uint32_t f = 0; f < shape.num_frames; ++f) {
      draco::DecoderBuffer buffer;
      buffer.Init(reinterpret_cast<const char*>(in.buffers[f].data()), in.buffers[f].size());
      auto decoded = decoder.DecodeMeshFromBuffer(&buffer);
      if (!decoded.ok())
        return Status(StatusCode::kCorruptData, decoded.status().error_msg_string());
      const draco::Mesh& mesh = *decoded.value();
      if (mesh.num_points() != original_of_point_.size())
        return Status(StatusCode::kCorruptData, "draco: point count changed");
      const draco::PointAttribute* positions =
          mesh.GetNamedAttribute(draco::GeometryAttribute::POSITION);
      float* out = xyz + size_t(f) * 3 * shape.num_vertices;
      for (uint32_t p = 0; p < mesh.num_points(); ++p)
        positions->ConvertValue<float>(positions->mapped_index(draco::PointIndex(p)), 3,
                                       out + 3 * original_of_point_[p]);
    }
    return Status::Ok();
  }

 private:
  static BenchAnimation FirstFrameOnly(const BenchAnimation& animation) {
    BenchAnimation first;
    first.num_vertices = animation.num_vertices;
    first.num_frames = 1;
    first.triangles = animation.triangles;
    first.times = {animation.times[0]};
    first.frames = {animation.frames[0]};
    first.xyz32.assign(animation.frame32(0), animation.frame32(0) + 3 * animation.num_vertices);
    first.bounds = animation.bounds;
    return first;
  }

  // Connectivity and an empty position attribute; SetPositions fills it.
  static std::unique_ptr<draco::Mesh> MakeMesh(const BenchAnimation& animation) {
    auto mesh = std::make_unique<draco::Mesh>();
    mesh->set_num_points(animation.num_vertices);
    draco::GeometryAttribute position;
    position.Init(draco::GeometryAttribute::POSITION, nullptr, 3, draco::DT_FLOAT32, false,
                  3 * sizeof(float), 0);
    mesh->AddAttribute(position, true, animation.num_vertices);
    const uint32_t triangles = uint32_t(animation.triangles.size() / 3);
    mesh->SetNumFaces(triangles);
    for (uint32_t t = 0; t < triangles; ++t) {
      draco::Mesh::Face face;
      for (int c = 0; c < 3; ++c) face[c] = draco::PointIndex(animation.triangles[3 * t + c]);
      mesh->SetFace(draco::FaceIndex(t), face);
    }
    return mesh;
  }

  static void SetPositions(const float* xyz, draco::Mesh* mesh) {
    draco::PointAttribute* position = mesh->attribute(
        mesh->GetNamedAttributeId(draco::GeometryAttribute::POSITION));
    for (uint32_t i = 0; i < mesh->num_points(); ++i)
      position->SetAttributeValue(draco::AttributeValueIndex(i), xyz + 3 * i);
  }

  Status EncodeMesh(const draco::Mesh& mesh, const float origin[3], float range,
                    draco::EncoderBuffer* buffer) const {
    draco::Encoder encoder;
    encoder.SetSpeedOptions(kBestCompressionSpeed, kBestCompressionSpeed);
    encoder.SetEncodingMethod(draco::MESH_EDGEBREAKER_ENCODING);
    encoder.SetAttributeExplicitQuantization(draco::GeometryAttribute::POSITION, bits_, 3,
                                             origin, range);
    const draco::Status status = encoder.EncodeMeshToBuffer(mesh, buffer);
    if (!status.ok()) return Status(StatusCode::kIoError, "draco: " + status.error_msg_string());
    return Status::Ok();
  }

  int bits_;
  QuantizationGrid grid_;
  float origin_[3] = {0, 0, 0};
  float range_ = 0;
  std::vector<uint32_t> original_of_point_;  // decoded point -> input vertex
};

}  // namespace

std::unique_ptr<Codec> MakeDracoCodec(int bits, const Bounds& sequence_bounds) {
  return std::make_unique<DracoCodec>(bits, sequence_bounds);
}

}  // namespace dynapack::bench
