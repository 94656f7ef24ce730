#pragma once
/// @file
/// ritzen_accel: mass and road grade from a least-squares straight line through the points of an
/// acceleration, gear by gear, filtered over the last 15 fits by a min/max-trimmed mean
/// ([Ritzén 1998]: Emil Ritzén, "Adaptive Vehicle Weight Estimation", Linköping University master's
/// thesis LiTH-ISY-EX-1883, with Scania, 1998; §4.1 and Fig. 6.3, the filter of ch. 6).
///
/// @system RitzenAccel
///   inputs   the decoded bus, through WheelTorqueLine
///   outputs  Estimate: mass [kg] (with the variance of the trimmed mean), grade [rad] of the last fit
///   state    the current segment's LineFit, the trimmed-mean window of fitted masses
///   parameters  RitzenAccelOptions; NominalVehicle (J_w, r_w, C_r and the line model's)
///
/// A segment collects the points that are usable, in a forward gear valid for ≥ gear_validity_s
/// with the engine driving (M_c > 0): the thesis's "full throttle acceleration ... at different
/// gears as clusters" (Fig. 6.3), in everyday driving any stretch of pulling. Shifts do not end a
/// segment (their points are left out); a break longer than max_break_s or a segment longer than
/// window_s does, since "f_3(m_t, χ) must be regarded as a constant during the estimation" (ch. 4):
/// grade and wind must not change within it. At its end the line is fitted by least squares
/// (LineFit, "estimating the line can be done with LMS", §4.1):
///   k = S_xy/S_xx, l = ȳ − k·x̄,  m = (k − J_w)/r_w²,  sin θ = l/(m·g·r_w) − C_r
/// (the sign of l as in ritzen_shift.hpp, erratum of the extraction), accepted when the segment has
/// ≥ min_points_s of points, the standard deviation of its accelerations is ≥ min_accel_spread
/// (the spread is what the slope is learnt from) and m lies within [0.5·unladen, 2·max].
///
/// Mass: the trimmed mean of the last window_events fits, valid once min_events fits are in it.
/// Grade: the last fit's, valid for grade_hold_s after it while the mass is valid.
/// Limit (the thesis's C4-6): a grade or wind that changes within a segment biases the fit (−18 %
/// on a road of 1 % ± 2 % over 300 m, tests/estimators/ritzen_accel_test.cpp).

#include <cstdint>
#include <string>
#include <vector>

#include "estimators/estimator.hpp"
#include "estimators/line_fit.hpp"
#include "estimators/nominal_vehicle.hpp"
#include "estimators/trimmed_mean.hpp"
#include "estimators/wheel_torque_line.hpp"

namespace wb {

/// Options of ritzen_accel, SI. The thesis gives none of them but the filter's 15.
struct RitzenAccelOptions {
  /// grid, Butterworth, speed source. The cut-off is 1 Hz, not ritzen_shift's 3 Hz: least squares
  /// takes the noise of x = ω̇_w for spread, and its slope shrinks by var(x)/(var(x) + var(n_x))
  /// (errors in variables); with the production sensors 3 Hz cost 18–36 % of the mass, 1 Hz −0.6 …
  /// −4.3 % (docs/estimators/ritzen_accel.md).
  WheelTorqueLine::Options line = [] {
    WheelTorqueLine::Options o;
    o.filter_cutoff_hz = 1.0;
    return o;
  }();
  double gear_validity_s = 1.0;        ///< a gear's points count from this long after it engaged [s]
  double window_s = 20.0;              ///< longest segment [s]
  double max_break_s = 3.0;            ///< a longer stretch without a usable point ends the segment [s]
  double min_points_s = 3.0;           ///< least time of points in a segment [s]
  double min_accel_spread_mps2 = 0.1;  ///< least standard deviation of a segment's accelerations [m/s²]
  int window_events = 15;              ///< trimmed-mean window ([Ritzén 1998] ch. 6: 15)
  int min_events = 15;                 ///< fits before the mass is valid (≤ window_events)
  double grade_hold_s = 10.0;          ///< a fit's grade is valid this long after the segment ends [s]
  /// Throws InputError naming the first invalid option.
  void validate() const;
};

/// One accepted least-squares fit, for tests and traces.
struct AccelFit {
  double t_s = 0.0;             ///< end of its segment [s]
  double mass_kg = 0.0;         ///< its mass [kg]
  double grade_rad = 0.0;       ///< its grade [rad]
  double accel_std_mps2 = 0.0;  ///< standard deviation of its points' accelerations [m/s²]
  std::size_t points = 0;       ///< points fitted
};

/// What ritzen_accel has done so far.
struct RitzenAccelDiagnostics {
  std::uint64_t points = 0;          ///< line points seen
  std::uint64_t segments = 0;        ///< segments closed
  std::uint64_t short_segments = 0;  ///< too few points
  std::uint64_t flat_segments = 0;   ///< too little spread of acceleration
  std::uint64_t implausible = 0;     ///< fits whose mass fell outside the band
  std::uint64_t fits = 0;            ///< accepted fits
  double last_mass_kg = 0.0;         ///< the last accepted fit's mass [kg]
};

/// Mass and grade from least-squares lines over accelerations (see file comment).
class RitzenAccel final : public Estimator {
 public:
  /// An estimator called `name` for `vehicle`, reading a bus that carries `signals`.
  RitzenAccel(std::string name, const NominalVehicle& vehicle, const SignalSet& signals, const RitzenAccelOptions& options);

  /// Reads the bus at t_s: the line points that became complete, and the segments they close.
  void update(double t_s, const SignalSnapshot& signals) override;
  /// Current mass (the trimmed mean) and grade (the last one's).
  Estimate estimate() const override { return estimate_; }
  /// Instance name.
  const std::string& name() const override { return name_; }
  /// Counters and the last fit.
  const RitzenAccelDiagnostics& diagnostics() const { return diagnostics_; }
  /// Every accepted fit, in order.
  const std::vector<AccelFit>& fits() const { return fits_; }

 private:
  void on_point(const LinePoint& p);
  void close_segment(double t_s);

  std::string name_;
  RitzenAccelOptions options_;
  NominalVehicle vehicle_;
  WheelTorqueLine line_;
  LineFit segment_;
  double segment_start_s_ = 0.0;
  double last_point_s_ = 0.0;
  TrimmedMean masses_;
  double last_fit_s_ = -1e300;
  std::vector<AccelFit> fits_;
  Estimate estimate_;
  RitzenAccelDiagnostics diagnostics_;
};

}  // namespace wb
