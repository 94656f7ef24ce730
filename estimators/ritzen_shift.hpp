#pragma once
/// @file
/// ritzen_shift: mass and road grade from two points of Ritzén's straight line, one just before a
/// gear is disengaged and one in neutral, filtered over the last 15 events by a min/max-trimmed mean
/// ([Ritzén 1998]: Emil Ritzén, "Adaptive Vehicle Weight Estimation", Linköping University master's
/// thesis LiTH-ISY-EX-1883, with Scania, 1998; §4.2, §5.5 and ch. 6).
///
/// @system RitzenShift
///   inputs   the decoded bus, through WheelTorqueLine (speed, actual and friction torque, gear,
///            driveline engaged, clutch and brake switches)
///   outputs  Estimate: mass [kg] (with the variance of the trimmed mean), grade [rad] (positive
///            uphill) of the last event
///   state    the last (window_a + guard_a) of line points, the neutral phase's points, the
///            trimmed-mean window of event masses
///   parameters  RitzenShiftOptions; NominalVehicle (J_w, r_w, C_r and the line model's)
///
/// Event (one per disengagement, "by measuring the acceleration and torque just before and when a
/// gear is disengaged, a big difference in acceleration is measured", §4.2):
///   A = mean of the points in [t_d − guard_a − window_a, t_d − guard_a), every one usable, in the
///       same forward gear, the gear valid for ≥ gear_validity_s and the engine driving (M_c > 0);
///   B = mean of the usable neutral points in [t_d + settle_b, t_e − guard_b), at most max_window_b
///       long, t_e the end of neutral (re-engagement, brake, a hole in the data);
///   k = (y_A − y_B)/(x_A − x_B),  l = y_A − k·x_A   (the line through both; LineFit)
///   m = (k − J_w)/r_w²,  sin θ = l/(m·g·r_w) − C_r
/// accepted when B lasted ≥ min_window_b, x_A − x_B ≥ min_accel_diff/r_w and m lies within
/// [0.5·unladen, 2·max] (a harness guard, not the thesis's). settle_b skips the ringing right after
/// disengagement ("by avoiding velocity measurements when oscillations usually occur", §4.2).
///
/// Erratum followed (docs/estimators/ritzen_shift.md): the extraction's sketch writes
/// χ = −(l/(m·r_w) + c_r1)/g with l = −m·r_w·(c_r1 + g·sin χ); but eq. 3.20 moved to the form
/// y = k·x + l gives l = +m·r_w·(c_r1 + g·sin χ) (c_r1 in N/kg = g·C_r), so sin χ = l/(m·g·r_w) − C_r.
///
/// Mass: the trimmed mean (TrimmedMean) of the last window_events event masses, valid once it
/// holds min_events of them. Grade: the last event's, valid for grade_hold_s after it while the
/// mass is valid (the thesis shows it filtered, without saying how).

#include <cstdint>
#include <string>
#include <vector>

#include "estimators/estimator.hpp"
#include "estimators/nominal_vehicle.hpp"
#include "estimators/trimmed_mean.hpp"
#include "estimators/wheel_torque_line.hpp"

namespace wb {

/// Options of ritzen_shift, SI (the registry converts km/h). The thesis gives none of the timings.
struct RitzenShiftOptions {
  WheelTorqueLine::Options line;     ///< grid, Butterworth, speed source
  double gear_validity_s = 1.0;      ///< the gear must have been engaged this long before A [s]
  double window_a_s = 0.5;           ///< length of the pre-shift window A [s]
  double guard_a_s = 0.1;            ///< A ends this long before the disengagement is seen [s]
  double settle_b_s = 0.2;           ///< B starts this long after the disengagement [s]
  double guard_b_s = 0.1;            ///< B ends this long before the re-engagement is seen [s]
  double min_window_b_s = 0.2;       ///< shortest usable B [s]
  double max_window_b_s = 1.0;       ///< longest B [s]
  double min_accel_diff_mps2 = 0.1;  ///< least a_A − a_B [m/s²]
  int window_events = 15;            ///< trimmed-mean window ([Ritzén 1998] ch. 6: 15)
  int min_events = 15;               ///< events before the mass is valid (≤ window_events)
  double grade_hold_s = 10.0;        ///< the grade of an event is valid this long [s]
  /// Throws InputError naming the first invalid option.
  void validate() const;
};

/// One accepted gear-shift event, for tests and traces.
struct ShiftEvent {
  double t_s = 0.0;        ///< time of the disengagement [s]
  int gear = 0;            ///< the gear left
  double x_a = 0.0, y_a = 0.0;  ///< point A [rad/s², N·m]
  double x_b = 0.0, y_b = 0.0;  ///< point B [rad/s², N·m]
  double torque_a_nm = 0.0;     ///< mean net engine torque M_c over window A [N·m]
  double window_b_s = 0.0;      ///< length of window B [s]
  double mass_kg = 0.0;    ///< this event's mass [kg]
  double grade_rad = 0.0;  ///< this event's grade [rad]
};

/// What ritzen_shift has done so far.
struct RitzenShiftDiagnostics {
  std::uint64_t points = 0;         ///< line points seen
  std::uint64_t disengagements = 0; ///< engaged → not engaged transitions seen
  std::uint64_t no_point_a = 0;     ///< disengagements without a clean window A
  std::uint64_t short_b = 0;        ///< neutral phases too short for B
  std::uint64_t small_contrast = 0; ///< events with x_A − x_B too small
  std::uint64_t implausible = 0;    ///< events whose mass fell outside the band
  std::uint64_t events = 0;         ///< accepted events
  ShiftEvent last;                  ///< the last accepted event
};

/// Mass and grade from gear-shift events (see file comment).
class RitzenShift final : public Estimator {
 public:
  /// An estimator called `name` for `vehicle`, reading a bus that carries `signals`.
  RitzenShift(std::string name, const NominalVehicle& vehicle, const SignalSet& signals, const RitzenShiftOptions& options);

  /// Reads the bus at t_s: the line points that became complete, and the shift events they close.
  void update(double t_s, const SignalSnapshot& signals) override;
  /// Current mass (the trimmed mean) and grade (the last one's).
  Estimate estimate() const override { return estimate_; }
  /// Instance name.
  const std::string& name() const override { return name_; }
  /// Counters and the last event.
  const RitzenShiftDiagnostics& diagnostics() const { return diagnostics_; }
  /// Every accepted event, in order (the spread of single estimates, [Ritzén 1998] Figs. 6.4–6.7).
  const std::vector<ShiftEvent>& events() const { return events_; }

 private:
  struct Sample {
    double t_s, x, y, torque_nm;
    int gear;
    bool ok;  // usable, engaged and driving, gear valid
  };
  void on_point(const LinePoint& p);
  void on_disengaged(double t_d);
  void close_neutral();
  void accept(const ShiftEvent& e);

  std::string name_;
  RitzenShiftOptions options_;
  NominalVehicle vehicle_;
  WheelTorqueLine line_;
  std::vector<Sample> history_;  // ring of the last points, for A
  std::size_t history_head_ = 0, history_size_ = 0;
  std::vector<Sample> neutral_;  // the current neutral phase's points, for B
  bool was_engaged_ = false;
  bool in_neutral_ = false;
  double t_disengaged_s_ = 0.0;
  ShiftEvent pending_;
  TrimmedMean masses_;
  double last_event_s_ = -1e300;
  std::vector<ShiftEvent> events_;
  Estimate estimate_;
  RitzenShiftDiagnostics diagnostics_;
};

}  // namespace wb
