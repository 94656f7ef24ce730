#pragma once
/// @file
/// The estimate filter of [Ritzén 1998] §6: "The filter used in all estimations works with 15
/// estimations at a time. The maximum and minimum values are discarded and a mean value of the rest
/// is presented." Implemented as a sliding window over the last `capacity` values (the thesis does
/// not say whether its window slides or is block-wise; sliding gives a value after every event).
///
/// @system TrimmedMean
///   input   one value per push (any unit; an event's estimate)
///   output  mean of the window without its one largest and one smallest value; the variance of
///           that mean, s²/(n − 2) with s² the sample variance of the n − 2 values kept
///   state   the last `capacity` values, oldest first
///   parameters  capacity N ≥ 3
///   m̄ = (Σ_window x − max x − min x)/(n − 2),  n = number of values held (≤ N), defined for n ≥ 3
///
/// Why trim: besides the white measurement noise, shuffle on a bumpy road or at the trailer's
/// coupling makes single estimates "differ a lot from the mean value" (§5.5); the one largest and
/// smallest go before averaging.

#include <cstddef>
#include <vector>

namespace wb {

/// Sliding min/max-trimmed mean (see file comment).
class TrimmedMean {
 public:
  /// A window of `capacity` values; InputError unless capacity ≥ 3.
  explicit TrimmedMean(std::size_t capacity);

  /// Adds a value (a non-finite one is ignored), dropping the oldest of a full window.
  void push(double value);
  /// The trimmed mean; NaN while fewer than 3 values are held.
  double mean() const;
  /// Variance of the trimmed mean, s²/(n − 2); NaN while fewer than 4 values are held.
  double variance() const;
  /// Number of values held.
  std::size_t size() const { return size_; }
  /// Window length.
  std::size_t capacity() const { return values_.size(); }
  /// True when the window holds `capacity` values.
  bool full() const { return size_ == values_.size(); }
  /// Forgets every value.
  void clear() { size_ = 0; }

 private:
  std::vector<double> values_;  // ring, oldest at head_
  std::size_t head_ = 0;
  std::size_t size_ = 0;
};

}  // namespace wb
