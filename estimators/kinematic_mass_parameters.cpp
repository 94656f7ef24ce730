#include "estimators/kinematic_mass_parameters.hpp"

#include "core/units.hpp"

namespace wb {

std::vector<ParameterSpec> kinematic_regression_parameters() {
  const KinematicGradeRegression::Options d;
  return {
      ParameterSpec::number("filter_cutoff_hz", d.regression.filter_cutoff_hz, 0.01, 24.0,
                            "cut-off of the 2nd-order pre-filters [Hz], below both Nyquist frequencies ([Shuttle 2024] §3.7: 4)"),
      ParameterSpec::number("speed_period_s", d.regression.speed_period_s, 0.001, 1.0,
                            "wheel-speed frame period the filters are designed for [s] (the shuttle's 0.02)"),
      ParameterSpec::number("accel_period_s", d.accel_period_s, 0.001, 1.0,
                            "longitudinal-acceleration frame period its filter is designed for [s] (the shuttle's 0.1)"),
      ParameterSpec::number("min_speed_kmh", /* = thesis_regression()'s */ 40.0, 0.0, 200.0,
                            "no update below this speed [km/h] ([Shuttle 2024] §3.6: 40)"),
      ParameterSpec::number("settle_s", d.regression.settle_s, 0.0, 60.0,
                            "the gate's conditions must hold this long before updates [s] (the thesis: 0)"),
      ParameterSpec::number("rolling_resistance_per_kmh", d.rolling_resistance_per_kmh, 0.0, 0.1,
                            "k_v of f_r = C_r·(1 + k_v·v) [1/(km/h)] ([Shuttle 2024] eq. 2.3: 1/160)"),
  };
}

KinematicGradeRegression::Options kinematic_regression_options(const EstimatorParameters& p) {
  KinematicGradeRegression::Options o;
  o.regression.filter_cutoff_hz = p.number("filter_cutoff_hz");
  o.regression.speed_period_s = p.number("speed_period_s");
  o.regression.min_speed_mps = p.number("min_speed_kmh") * kKmhToMps;
  o.regression.settle_s = p.number("settle_s");
  o.accel_period_s = p.number("accel_period_s");
  o.rolling_resistance_per_kmh = p.number("rolling_resistance_per_kmh");
  return o;
}

std::vector<std::vector<SignalName>> kinematic_regression_needs() {
  return {{bus_signal::kWheelSpeed},
          {bus_signal::kMotorTorque, bus_signal::kActualEngineTorque},
          {bus_signal::kLongitudinalAccel},
          {bus_signal::kBrakeSwitch}};
}

}  // namespace wb
