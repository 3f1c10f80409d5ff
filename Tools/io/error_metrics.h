// Distortion measures of this field, accumulated one frame at a time so that
// whole animations never need to be in memory.
#ifndef DYNAPACK_TOOLS_ERROR_METRICS_H_
#define DYNAPACK_TOOLS_ERROR_METRICS_H_

#include <cstddef>
#include <cstdint>

namespace dynapack::io {

class ErrorAccumulator {
 public:
  // One frame: original and decoded coordinates, 3 x num_vertices each.
  void AddFrame(const double* original, const double* decoded, uint32_t num_vertices);
  void AddFrame(const double* original, const float* decoded, uint32_t num_vertices);

  double max_abs_error() const { return max_abs_; }
  double rms_error() const;  // over every coordinate
  // Karni-Gotsman: 100 ||A - A~||_F / ||A - E(A)||_F, E(A) = per-frame centroid.
  double kg_error() const;
  double bbox_diagonal() const;  // of the originals seen so far
  uint64_t coordinates() const { return count_; }

 private:
  template <typename T>
  void Add(const double* original, const T* decoded, uint32_t num_vertices);
  double max_abs_ = 0, sum_sq_err_ = 0, sum_sq_dev_ = 0;
  uint64_t count_ = 0;
  double lo_[3] = {1e300, 1e300, 1e300}, hi_[3] = {-1e300, -1e300, -1e300};
};

}  // namespace dynapack::io

#endif  // DYNAPACK_TOOLS_ERROR_METRICS_H_
