// The frames a coder holds: the one being coded and up to `window` frames
// before it, the references a frame may be predicted from. Slot f mod
// (window + 1) holds frame f; each slot knows which frame it holds, so a
// reference that is not there is noticed, never read stale. A slot is sized
// when first used, so memory follows the frames actually coded.
#ifndef DYNAPACK_FRAME_RING_H_
#define DYNAPACK_FRAME_RING_H_

#include <algorithm>
#include <cstdint>
#include <vector>

namespace dynapack {

template <typename T>
class BasicFrameRing {
 public:
  BasicFrameRing() = default;
  BasicFrameRing(uint32_t window, size_t values_per_frame)
      : slots_(size_t(window) + 1), held_(size_t(window) + 1, -1), values_(values_per_frame) {}

  uint32_t window() const { return uint32_t(slots_.size() - 1); }

  // The slot frame f is coded into. It holds nothing until Hold(f).
  T* Slot(uint32_t f) {
    const size_t j = f % slots_.size();
    held_[j] = -1;
    // One spare value: the frame codec loads four at a time (predictors.h).
    if (slots_[j].size() != values_ + 1) slots_[j].assign(values_ + 1, 0);
    return slots_[j].data();
  }
  void Hold(uint32_t f) { held_[f % slots_.size()] = f; }
  // Frame f's values, or null when the ring does not hold it.
  const T* Find(int64_t f) const {
    if (f < 0) return nullptr;
    const size_t j = size_t(f) % slots_.size();
    return held_[j] == f ? slots_[j].data() : nullptr;
  }

  // Forgets every frame (the values stay allocated).
  void Forget() { std::fill(held_.begin(), held_.end(), -1); }

 private:
  std::vector<std::vector<T>> slots_;
  std::vector<int64_t> held_;
  size_t values_ = 0;
};

using FrameRing = BasicFrameRing<int32_t>;  // quantized positions

}  // namespace dynapack

#endif  // DYNAPACK_FRAME_RING_H_
