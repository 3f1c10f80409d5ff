#include <dynapack/dynapack.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

namespace dynapack {

const char* PredictorName(Predictor predictor) {
  switch (predictor) {
    case Predictor::kSpace: return "space";
    case Predictor::kTime: return "time";
    case Predictor::kElp: return "elp";
    case Predictor::kReplica: return "replica";
    case Predictor::kAuto: return "auto";
    case Predictor::kDefault: return "default";
  }
  return "unknown";
}

std::optional<Predictor> ParsePredictor(const std::string& name) {
  for (Predictor p : {Predictor::kSpace, Predictor::kTime, Predictor::kElp, Predictor::kReplica, Predictor::kAuto,
                      Predictor::kDefault})
    if (name == PredictorName(p)) return p;
  return std::nullopt;
}

double Bounds::LargestExtent() const {
  return std::max({max[0] - min[0], max[1] - min[1], max[2] - min[2]});
}

double FileInfo::BitsPerCoordinate() const {
  const double coords = 3.0 * num_vertices * num_frames;
  return coords > 0 ? 8.0 * double(file_bytes) / coords : 0.0;
}

const char* AssociationName(Association association) {
  switch (association) {
    case Association::kPoint: return "point";
    case Association::kCell: return "cell";
    case Association::kField: return "field";
  }
  return "unknown";
}

const char* ValueTypeName(ValueType type) {
  static const char* const kNames[] = {"int8",  "uint8",  "int16",   "uint16",  "int32", "uint32",
                                       "int64", "uint64", "float32", "float64", "string"};
  return size_t(type) < sizeof(kNames) / sizeof(kNames[0]) ? kNames[size_t(type)] : "unknown";
}

size_t ValueTypeSize(ValueType type) {
  static const size_t kSizes[] = {1, 1, 2, 2, 4, 4, 8, 8, 4, 8, 0};
  return size_t(type) < sizeof(kSizes) / sizeof(kSizes[0]) ? kSizes[size_t(type)] : 0;
}

std::optional<Tolerance> ParseTolerance(const std::string& text) {
  if (text == "lossless") return Tolerance{};
  const bool relative = text.rfind("rel:", 0) == 0;
  const std::string number = relative ? text.substr(4) : text;
  if (number.empty()) return std::nullopt;
  char* end = nullptr;
  const double value = std::strtod(number.c_str(), &end);
  if (end != number.c_str() + number.size() || !std::isfinite(value) || value < 0) return std::nullopt;
  Tolerance t;
  t.mode = value == 0 ? Tolerance::Mode::kLossless
                      : relative ? Tolerance::Mode::kRelative : Tolerance::Mode::kAbsolute;
  t.value = value;
  return t;
}

std::string NumberText(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.9g", v);
  return text;
}

std::string ToleranceText(const Tolerance& tolerance) {
  if (tolerance.mode == Tolerance::Mode::kLossless) return "lossless";
  std::ostringstream out;
  out.precision(6);
  if (tolerance.mode == Tolerance::Mode::kRelative) out << "rel:";
  out << tolerance.value;
  return out.str();
}

const char* Version() { return DYNAPACK_VERSION_STRING; }

}  // namespace dynapack
