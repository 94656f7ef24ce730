#pragma once
/// @file
/// The gear-ratio threshold filter of [Eriksson 2009] §5.2: the raw ratio î = ω_e/ω_out is noisy
/// and lags when filtered, but the gearbox's ratios are known, so î is mapped to the nearest one with
/// decision boundaries at the midpoints between neighbours.
///
/// @system GearRatioQuantiser
///   input   î = ω_e/ω_out [-] (engine over gearbox output speed)
///   output  gear n (1-based), or 0 when î is outside (0, highest ratio's upper boundary]
///   parameters  the ratios i_v(1) > i_v(2) > … (NominalVehicle::gear_ratios)
///   gear n  ⇔  (i_v(n+1) + i_v(n))/2 < î ≤ (i_v(n) + i_v(n−1))/2
/// The thesis gives the range condition 0 < î ≤ i_v(highest) only; outside it (î above half a step
/// beyond first gear, or not positive: clutch open, standstill) it gives no gear (0): the caller
/// must not feed the mass filter then. The outer boundaries mirror the inner ones: first gear's
/// upper boundary lies half its step to second above it, top gear's lower one half its step below.

#include <vector>

namespace wb {

/// Nearest-gear quantiser with midpoint thresholds (see file comment).
class GearRatioQuantiser {
 public:
  /// A quantiser for `ratios`, first gear first, strictly decreasing and positive (InputError otherwise).
  explicit GearRatioQuantiser(std::vector<double> ratios);
  /// The gear (1-based) whose band holds `ratio`, or 0 for none (NaN, ≤ 0, outside the bands).
  int quantise(double ratio) const;

 private:
  std::vector<double> ratios_;
  std::vector<double> upper_;  // upper boundary of gear n's band, index n − 1
  std::vector<double> lower_;  // lower boundary
};

}  // namespace wb
