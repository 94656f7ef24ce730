#include "estimators/z_score_selection.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/units.hpp"

namespace wb {

ZScoreSelection::ZScoreSelection(std::size_t capacity) : capacity_(capacity) {
  WB_CHECK(capacity >= 1, "a trip must hold at least one sample");
  masses_.reserve(capacity);
  scratch_.reserve(capacity);
}

bool ZScoreSelection::add(double mass_kg) {
  if (full()) return false;
  masses_.push_back(mass_kg);
  return true;
}

ZScoreSelection::Result ZScoreSelection::select(TripSelection selection) const {
  WB_CHECK(!masses_.empty(), "a trip's mass needs at least one sample");
  const auto n = static_cast<double>(masses_.size());
  Result r;
  double sum = 0.0;
  for (const double x : masses_) sum += x;
  r.mean_kg = sum / n;
  double ss = 0.0;
  for (const double x : masses_) ss += (x - r.mean_kg) * (x - r.mean_kg);
  r.std_kg = masses_.size() > 1 ? std::sqrt(ss / (n - 1.0)) : 0.0;
  const double var = r.std_kg * r.std_kg;
  switch (selection) {
    case TripSelection::kNearestMean: {
      // smallest |Z| = smallest |x − μ| (σ is common to all); the first of equals
      for (std::size_t i = 1; i < masses_.size(); ++i) {
        if (std::abs(masses_[i] - r.mean_kg) < std::abs(masses_[r.index] - r.mean_kg)) r.index = i;
      }
      r.mass_kg = masses_[r.index];
      r.variance_kg2 = var;
      break;
    }
    case TripSelection::kMean:
      r.mass_kg = r.mean_kg;
      r.variance_kg2 = var / n;
      break;
    case TripSelection::kMedian: {
      scratch_.assign(masses_.begin(), masses_.end());
      std::sort(scratch_.begin(), scratch_.end());
      const std::size_t h = scratch_.size() / 2;
      r.mass_kg = scratch_.size() % 2 == 1 ? scratch_[h] : 0.5 * (scratch_[h - 1] + scratch_[h]);
      r.variance_kg2 = 0.5 * kPi * var / n;  // asymptotic variance of the median of normal samples
      break;
    }
  }
  r.z = r.std_kg > 0.0 ? (r.mass_kg - r.mean_kg) / r.std_kg : 0.0;
  return r;
}

}  // namespace wb
