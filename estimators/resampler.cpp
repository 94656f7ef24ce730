#include "estimators/resampler.hpp"

#include <cmath>
#include <limits>
#include <string>

#include "core/error.hpp"

namespace wb {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace

Resampler::Resampler(double max_gap_s, std::size_t capacity) : max_gap_s_(max_gap_s) {
  require_input(std::isfinite(max_gap_s) && max_gap_s > 0.0,
                "resampler: max_gap_s = " + std::to_string(max_gap_s) + " must be > 0");
  require_input(capacity >= 2, "resampler: capacity = " + std::to_string(capacity) + " must be >= 2");
  ring_.resize(capacity);
}

void Resampler::push(double t_s, double value) {
  if (!std::isfinite(t_s)) return;
  if (size_ > 0) {
    const double last = at(size_ - 1).t_s;
    if (t_s < last) return;  // out of order: a sample in the past cannot be placed
    if (t_s == last) {
      ring_[(head_ + size_ - 1) % ring_.size()].value = value;
      return;
    }
  }
  if (size_ == ring_.size()) {
    head_ = (head_ + 1) % ring_.size();  // drop the oldest
    --size_;
  }
  ring_[(head_ + size_) % ring_.size()] = Sample{t_s, value};
  ++size_;
}

std::size_t Resampler::last_at_or_before(double t_s) const {
  // Queries sit a little behind the newest sample: search from the newest end.
  for (std::size_t n = size_; n > 0; --n) {
    if (at(n - 1).t_s <= t_s) return n - 1;
  }
  return size_;
}

double Resampler::interpolate(double t_s) const {
  const std::size_t i = last_at_or_before(t_s);
  if (i == size_) return kNaN;
  const Sample& a = at(i);
  if (a.t_s == t_s) return a.value;  // NaN stays NaN
  if (i + 1 == size_) return kNaN;   // after the newest sample: not known yet
  const Sample& b = at(i + 1);
  if (b.t_s - a.t_s > max_gap_s_) return kNaN;
  return a.value + (b.value - a.value) * (t_s - a.t_s) / (b.t_s - a.t_s);
}

double Resampler::hold(double t_s) const {
  const std::size_t i = last_at_or_before(t_s);
  if (i == size_) return kNaN;
  const Sample& a = at(i);
  return t_s - a.t_s <= max_gap_s_ ? a.value : kNaN;
}

double Resampler::newest_t_s() const { return size_ > 0 ? at(size_ - 1).t_s : kNaN; }

}  // namespace wb
