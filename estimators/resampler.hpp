#pragma once
/// @file
/// One bus signal put on a uniform time grid: its frames arrive at their own rate (10–100 Hz on
/// J1939, with jitter and drops) and the estimator asks for its value at grid instants, as
/// [Ritzén 1998] §5.1 samples every CAN signal at 100 Hz ("to prevent additional aliasing ...
/// with low-pass filtering after resampling, extra distortion is avoided").
///
/// @system Resampler
///   input   samples (t_i [s], x_i), in time order, any unit; NaN marks a sample "not available"
///   output  x(t) at a query time t [s]: linear between the samples around t (interpolate), or the
///           last sample at or before t (hold, for discrete states such as the gear)
///   state   the most recent `capacity` samples
///   parameters  max_gap_s [s]: two samples farther apart than this bound no interpolation
///   interpolate(t) = x_i + (x_{i+1} − x_i)·(t − t_i)/(t_{i+1} − t_i),   t_i ≤ t ≤ t_{i+1}
///
/// A query the samples cannot answer — before the first, after the last (interpolate) or more than
/// max_gap_s after it (hold), across a gap longer than max_gap_s, next to a NaN sample — is NaN.
/// Queries must not go back in time by more than the samples kept: the estimator asks at a fixed
/// lag behind the newest frame, so that the frame after each grid instant has arrived.

#include <cstddef>
#include <vector>

namespace wb {

/// Linear (or hold) resampling of one irregularly sampled signal (see file comment).
class Resampler {
 public:
  /// A resampler keeping the last `capacity` (≥ 2) samples; InputError unless max_gap_s > 0 and capacity ≥ 2.
  explicit Resampler(double max_gap_s, std::size_t capacity = 64);

  /// Adds a sample at t_s (not earlier than the last one; an earlier one is ignored, one at the
  /// same time replaces it).
  void push(double t_s, double value);
  /// The value at t_s by linear interpolation between the samples around it; NaN if they cannot say.
  double interpolate(double t_s) const;
  /// The value of the last sample at or before t_s, if it is at most max_gap_s old; else NaN.
  double hold(double t_s) const;
  /// Time of the newest sample [s]; NaN before the first.
  double newest_t_s() const;
  /// Forgets every sample.
  void clear() { size_ = 0; }
  /// Number of samples kept.
  std::size_t size() const { return size_; }

 private:
  struct Sample {
    double t_s;
    double value;
  };
  const Sample& at(std::size_t i) const { return ring_[(head_ + i) % ring_.size()]; }  // i = 0: oldest
  std::size_t last_at_or_before(double t_s) const;  // index, or size_ if none

  double max_gap_s_;
  std::vector<Sample> ring_;
  std::size_t head_ = 0;
  std::size_t size_ = 0;
};

}  // namespace wb
