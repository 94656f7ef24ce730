#pragma once
/// @file
/// The per-trip selection of [RTME 2023] §2.3: of the masses one trip's filtered samples gave, the
/// one "with a better z-score" is the trip's mass. Z = (x − μ)/σ (eq. 15) with μ and σ the mean and
/// the sample (n − 1) standard deviation of the trip's masses (what reproduces Table 6: σ = 0.745,
/// z = −0.671 … 1.342). "Better" is read as the smallest |Z|, i.e. the sample nearest the trip mean;
/// the mean and the median are the variants a study can compare (extraction §6.3, T0-8).
///
/// @system ZScoreSelection
///   inputs   per-sample masses x_i [kg], at most `capacity` per trip (the seed's 50)
///   output   the selected mass [kg], its Z [-], the trip's μ [kg] and σ [kg]
///   state    the trip's masses (allocation-free after construction)

#include <cstddef>
#include <vector>

namespace wb {

/// How a trip's samples become its mass.
enum class TripSelection {
  kNearestMean = 0,  ///< the sample of smallest |Z| ([RTME 2023] §2.3, eq. 15); the first of ties
  kMean = 1,         ///< the mean μ of the samples
  kMedian = 2,       ///< the median of the samples
};

/// The trip's mass from its samples (see file comment).
class ZScoreSelection {
 public:
  /// What the selection found.
  struct Result {
    double mass_kg = 0.0;        ///< the selected mass [kg]
    double z = 0.0;              ///< Z of the selected mass [-] (0 when σ = 0)
    double mean_kg = 0.0;        ///< μ of the trip's samples [kg]
    double std_kg = 0.0;         ///< σ of the trip's samples, n − 1 in the denominator [kg] (0 for n < 2)
    std::size_t index = 0;       ///< which sample was selected (kNearestMean; else 0)
    /// Variance of the selected mass as the spread of the samples gives it [kg²]: σ² for one
    /// sample, σ²/n for the mean, (π/2)·σ²/n for the median. The spread only: a bias common to
    /// every sample (a wrong C_r, a grade bias) is not in it.
    double variance_kg2 = 0.0;
  };

  /// Room for `capacity` (≥ 1) samples per trip.
  explicit ZScoreSelection(std::size_t capacity);

  /// Adds a sample mass [kg]; false (nothing added) once the trip holds `capacity` samples.
  bool add(double mass_kg);
  /// Forgets the trip's samples (a new trip).
  void clear() { masses_.clear(); }
  /// Number of samples in the trip.
  std::size_t size() const { return masses_.size(); }
  /// True when the trip holds `capacity` samples.
  bool full() const { return masses_.size() >= capacity_; }
  /// The trip's samples, in the order they were added.
  const std::vector<double>& masses() const { return masses_; }
  /// The trip's mass by `selection` (needs at least one sample; InternalError with none).
  Result select(TripSelection selection) const;

 private:
  std::size_t capacity_;
  std::vector<double> masses_;
  mutable std::vector<double> scratch_;  // the median's sort
};

}  // namespace wb
