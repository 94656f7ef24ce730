#include "estimators/gear_ratio_quantiser.hpp"

#include <cmath>
#include <string>
#include <utility>

#include "core/error.hpp"

namespace wb {

GearRatioQuantiser::GearRatioQuantiser(std::vector<double> ratios) : ratios_(std::move(ratios)) {
  require_input(!ratios_.empty(), "gear ratio quantiser: no gear ratios");
  for (std::size_t i = 0; i < ratios_.size(); ++i) {
    require_input(std::isfinite(ratios_[i]) && ratios_[i] > 0.0 && (i == 0 || ratios_[i] < ratios_[i - 1]),
                  "gear ratio quantiser: ratio " + std::to_string(i + 1) + " = " + std::to_string(ratios_[i]) +
                      " must be positive and below the one before");
  }
  const std::size_t n = ratios_.size();
  upper_.resize(n);
  lower_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    // a single ratio has no neighbour: its band is ±25 % (a plausible half step of a geometric box)
    const double step_up = i > 0 ? ratios_[i - 1] - ratios_[i] : (n > 1 ? ratios_[0] - ratios_[1] : 0.5 * ratios_[0]);
    const double step_down = i + 1 < n ? ratios_[i] - ratios_[i + 1] : (n > 1 ? ratios_[n - 2] - ratios_[n - 1] : 0.5 * ratios_[0]);
    upper_[i] = ratios_[i] + 0.5 * step_up;
    lower_[i] = ratios_[i] - 0.5 * step_down;
  }
}

int GearRatioQuantiser::quantise(double ratio) const {
  if (!(ratio > 0.0) || !std::isfinite(ratio)) return 0;
  for (std::size_t i = 0; i < ratios_.size(); ++i) {
    if (ratio <= upper_[i] && ratio > lower_[i]) return static_cast<int>(i) + 1;
  }
  return 0;
}

}  // namespace wb
