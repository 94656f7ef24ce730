#include "estimators/trimmed_mean.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/error.hpp"

namespace wb {

TrimmedMean::TrimmedMean(std::size_t capacity) {
  require_input(capacity >= 3, "trimmed mean: the window of " + std::to_string(capacity) +
                                   " values is too short: it needs at least 3 (one kept beside the largest and smallest)");
  values_.resize(capacity);
}

void TrimmedMean::push(double value) {
  if (!std::isfinite(value)) return;
  if (size_ == values_.size()) {
    values_[head_] = value;
    head_ = (head_ + 1) % values_.size();
    return;
  }
  values_[(head_ + size_) % values_.size()] = value;
  ++size_;
}

double TrimmedMean::mean() const {
  if (size_ < 3) return std::numeric_limits<double>::quiet_NaN();
  double sum = 0.0, lo = values_[head_], hi = values_[head_];
  for (std::size_t i = 0; i < size_; ++i) {
    const double x = values_[(head_ + i) % values_.size()];
    sum += x;
    lo = std::min(lo, x);
    hi = std::max(hi, x);
  }
  return (sum - lo - hi) / static_cast<double>(size_ - 2);
}

double TrimmedMean::variance() const {
  if (size_ < 4) return std::numeric_limits<double>::quiet_NaN();
  // Drop one instance of the smallest and of the largest, then the sample variance of the rest.
  std::size_t i_lo = 0, i_hi = 0;
  for (std::size_t i = 1; i < size_; ++i) {
    const double x = values_[(head_ + i) % values_.size()];
    if (x < values_[(head_ + i_lo) % values_.size()]) i_lo = i;
    if (x >= values_[(head_ + i_hi) % values_.size()]) i_hi = i;
  }
  if (i_hi == i_lo) i_hi = (i_lo + 1) % size_;  // all equal: any other one
  const double m = mean();
  double ss = 0.0;
  for (std::size_t i = 0; i < size_; ++i) {
    if (i == i_lo || i == i_hi) continue;
    const double d = values_[(head_ + i) % values_.size()] - m;
    ss += d * d;
  }
  const auto kept = static_cast<double>(size_ - 2);
  return ss / (kept - 1.0) / kept;
}

}  // namespace wb
