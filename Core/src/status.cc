#include <dynapack/dynapack.h>

#include <algorithm>

namespace dynapack {

const char* PredictorName(Predictor predictor) {
  switch (predictor) {
    case Predictor::kSpace: return "space";
    case Predictor::kTime: return "time";
    case Predictor::kElp: return "elp";
    case Predictor::kReplica: return "replica";
  }
  return "unknown";
}

std::optional<Predictor> ParsePredictor(const std::string& name) {
  for (Predictor p : {Predictor::kSpace, Predictor::kTime, Predictor::kElp, Predictor::kReplica})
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

const char* Version() { return "1.0.0"; }

}  // namespace dynapack
