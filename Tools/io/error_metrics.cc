#include "error_metrics.h"

#include <algorithm>
#include <cmath>

namespace dynapack::io {

template <typename T>
void ErrorAccumulator::Add(const double* original, const T* decoded, uint32_t n) {
  if (n == 0) return;
  double centroid[3] = {0, 0, 0};
  for (uint32_t i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) centroid[k] += original[3 * i + k];
  for (double& c : centroid) c /= n;
  for (uint32_t i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) {
      const double o = original[3 * i + k];
      const double e = o - double(decoded[3 * i + k]);
      max_abs_ = std::max(max_abs_, std::fabs(e));
      sum_sq_err_ += e * e;
      const double d = o - centroid[k];
      sum_sq_dev_ += d * d;
      lo_[k] = std::min(lo_[k], o);
      hi_[k] = std::max(hi_[k], o);
    }
  }
  count_ += 3ull * n;
}

void ErrorAccumulator::AddFrame(const double* o, const double* d, uint32_t n) { Add(o, d, n); }
void ErrorAccumulator::AddFrame(const double* o, const float* d, uint32_t n) { Add(o, d, n); }

double ErrorAccumulator::rms_error() const {
  return count_ ? std::sqrt(sum_sq_err_ / double(count_)) : 0.0;
}

double ErrorAccumulator::kg_error() const {
  return sum_sq_dev_ > 0 ? 100.0 * std::sqrt(sum_sq_err_ / sum_sq_dev_) : 0.0;
}

double ErrorAccumulator::bbox_diagonal() const {
  if (!count_) return 0;
  double s = 0;
  for (int k = 0; k < 3; ++k) s += (hi_[k] - lo_[k]) * (hi_[k] - lo_[k]);
  return std::sqrt(s);
}

}  // namespace dynapack::io
