#pragma once
/// @file
/// The measurement model of [Ritzén 1998] (Emil Ritzén, "Adaptive Vehicle Weight Estimation",
/// Linköping University, LiTH-ISY-EX-1883, 1998), shared by ritzen_shift and ritzen_accel: it puts
/// the decoded J1939 bus on a 100 Hz grid and turns it into points (x, y) of the thesis's straight
/// line y = k·x + l (its eq. 4.1), with the gear-validity timer of its §5.4.
///
/// @system WheelTorqueLine
///   inputs (SignalSnapshot, SI, by name): the speed, by `speed_source`: front_axle_speed v [m/s]
///            (EBC2, the thesis's ABS front wheels: undriven, so free of traction slip),
///            output_shaft_speed ω_t [rad/s] (ETC1; v = ω_t·r_w/i_0) or wheel_speed [m/s] (CCVS1);
///            actual_engine_torque and nominal_friction_torque [fraction of T_ref] (friction taken
///            as 0 when the bus lacks it); engine_reference_torque T_ref [N·m] when carried (else the
///            nominal's); current_gear [-]; driveline_engaged, clutch_switch, brake_switch [0/1]
///            when carried. Any may be NaN, late or never received.
///   output  one LinePoint per grid instant t_k = k·h (h = sample_period_s), produced once every
///           frame up to t_k has arrived (at least resample_lag_s behind the newest frame)
///   state   one Resampler per signal, the last two grid speeds, the two Butterworth filters, the
///           gear-validity timer
///   parameters  Options below; NominalVehicle (r_w, i_g, i_0, η, J_e, J_gb, J_w, C_dA, ρ, T_ref)
///
/// Model (the thesis's eq. 3.20 with v_0 = 0, the K_g²(J_g + J_e) term moved to the measured side as
/// its §4 allows, and the nominal efficiency of the gears, which the thesis does not have):
///   y = M_c·K_g·η^(±1) − K_g²·(J_e + J_gb)·ω̇_w − ½·ρ·C_dA·v²·r_w     in gear (η → 1/η when M_c < 0)
///   y = −J_gb·K_g²·ω̇_w − ½·ρ·C_dA·v²·r_w                              gear in, clutch open
///   y = −½·ρ·C_dA·v²·r_w                                              neutral
///   x = ω̇_w = a/r_w,  and then  y = k·x + l,  k = J_w + m·r_w²,  l = m·r_w·(g·C_r + g·sin θ)
/// with M_c = (SPN 513 − SPN 514)·T_ref, K_g = i_g·i_0, ω̇_w the wheels' angular acceleration (no slip).
/// J_f (the final drive's inertia) is in the nominal wheel inertia here. Speed-dependent rolling
/// resistance is left out, as the thesis does (§5.5).
///
/// Acceleration: the symmetric difference of the thesis's eq. 5.2 on the 100 Hz speed,
///   a_{k−1} = (v_k − v_{k−2})/(2·h)   (one sample of delay: the point is dated t_{k−1}),
/// then the 2nd-order Butterworth low-pass of §5.2 (cut-off not given in the thesis). The same
/// filter runs on y: it is linear with unit DC gain, so filtered points lie on the same line
/// (noise aside) even while the filter mixes samples across a shift, and torque and acceleration
/// keep the same delay (the group-delay matching the extraction asks for).
///
/// Gear validity (§5.4: "a measure of how long time a certain gear is used which can be used to
/// avoid driveline oscillations"): the time since the pair (gear, driveline engaged) last changed.
/// The engaged state is SPN 560 (ETC1, 100 Hz) when carried, else gear > 0 and the clutch switch off.

#include <cstdint>
#include <vector>

#include "core/signal_snapshot.hpp"
#include "estimators/estimator_parameters.hpp"
#include "estimators/low_pass_filter.hpp"
#include "estimators/nominal_vehicle.hpp"
#include "estimators/resampler.hpp"

namespace wb {

/// One 100 Hz point of Ritzén's line (see file comment).
struct LinePoint {
  double t_s = 0.0;         ///< grid instant the point belongs to [s]
  double x = 0.0;           ///< filtered ω̇_w [rad/s²]
  double y = 0.0;           ///< filtered wheel torque less the known terms [N·m]
  double speed_mps = 0.0;   ///< speed at t_s, unfiltered [m/s]
  double net_torque_nm = 0.0;  ///< M_c at t_s, unfiltered [N·m] (0 in neutral)
  int gear = 0;             ///< forward gear engaged; 0 in neutral or with the driveline open
  bool engaged = false;     ///< the driveline transmits the engine's torque
  double validity_s = 0.0;  ///< time since (gear, engaged) last changed [s]
  /// the data was complete, the filters have settled, no brake, speed ≥ min_speed
  bool usable = false;
};

/// Bus signals → 100 Hz filtered points of Ritzén's line (see file comment).
class WheelTorqueLine {
 public:
  /// Where the speed comes from.
  enum class SpeedSource { kFrontAxle = 0, kOutputShaft = 1, kWheelBased = 2 };

  /// Grid, filter and usability settings.
  struct Options {
    double sample_period_s = 0.01;   ///< grid period h [s] ([Ritzén 1998] §5.1: 100 Hz)
    double resample_lag_s = 0.15;    ///< the grid runs at least this far behind the newest frame [s]
    double max_gap_s = 0.25;         ///< samples farther apart than this are a hole [s]
    double filter_cutoff_hz = 3.0;   ///< Butterworth cut-off [Hz], < 0.5/sample_period_s (not in the thesis)
    double min_speed_mps = 5.0 / 3.6;  ///< points below this speed are not usable [m/s]
    double settle_s = 0.5;           ///< points are not usable this long after the filters (re)start [s]
    SpeedSource speed_source = SpeedSource::kFrontAxle;  ///< which speed signal is differentiated
    /// Throws InputError naming the first invalid setting.
    void validate() const;
    /// The registry's parameters of these options, with `defaults` as their defaults, and their
    /// ranges (the keys ritzen_shift and ritzen_accel share).
    static std::vector<ParameterSpec> parameter_specs(const Options& defaults);
    /// The options from an estimator's parameters (every key of parameter_specs() present).
    static Options from_parameters(const EstimatorParameters& parameters);
  };

  /// A model of `vehicle` (validated) with `options` (validated) reading a bus that carries
  /// `signals`; InputError when the bus lacks the chosen speed, the actual torque or the gear, or
  /// neither bus nor vehicle has a reference torque.
  WheelTorqueLine(const NominalVehicle& vehicle, const SignalSet& signals, const Options& options);

  /// Reads the snapshot at time t_s and appends the grid points that became complete to
  /// `points()` (cleared first). Cheap when nothing changed.
  void update(double t_s, const SignalSnapshot& signals);
  /// The points produced by the last update(), oldest first.
  const std::vector<LinePoint>& points() const { return points_; }
  /// The options it was built with.
  const Options& options() const { return options_; }
  /// Times the chain was restarted for missing data.
  std::uint64_t restart_count() const { return restarts_; }

 private:
  struct Channel {
    std::size_t index;
    Resampler samples;
    std::uint64_t count = 0;
  };
  void read(Channel& channel, const SignalSnapshot& signals);
  void process(double t_k);
  void restart();
  double net_torque_nm(double t_s) const;
  double speed_mps(double t_s) const;

  Options options_;
  NominalVehicle vehicle_;
  double air_coeff_;          // ½·ρ·C_dA [kg/m]
  double speed_scale_;        // m/s per unit of the speed signal
  double reference_torque_nm_;
  Channel speed_, torque_, friction_, gear_, engaged_, clutch_, brake_;
  std::size_t reference_;
  std::uint64_t n_reference_ = 0;
  LowPassFilter x_filter_, y_filter_;
  std::vector<LinePoint> points_;
  std::int64_t next_k_ = 0;   // index of the next grid instant, t = k·h
  bool started_ = false;
  double v1_ = 0.0, v2_ = 0.0;  // v_{k−1}, v_{k−2}
  int speeds_ = 0;            // consecutive valid grid speeds (up to 2)
  double chain_start_s_ = 0.0;
  int state_gear_ = -2;       // (gear, engaged) of the last point, for the validity timer
  bool state_engaged_ = false;
  double state_since_s_ = 0.0;
  std::uint64_t restarts_ = 0;
};

}  // namespace wb
