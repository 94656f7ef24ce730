#pragma once
// Shared by the bus and decoder tests: a truth ramp and a loop that runs a bus over it.

#include <functional>
#include <vector>

#include "can/j1939_bus.hpp"
#include "core/truth_sample.hpp"

namespace wb::test {

/// A truck accelerating gently: every continuous quantity linear in time, so interpolation is exact.
/// Sensor options with every noise off (biases stay 0): values are exact up to quantisation.
inline SensorOptions noise_free() {
  SensorOptions options;
  options.wheel_speed_sigma_mps = 0.0;
  options.engine_speed_sigma_radps = 0.0;
  options.actual_torque_sigma = 0.0;
  options.accelerator_pedal_sigma = 0.0;
  return options;
}

inline TruthSample ramp_truth(double t_s) {
  TruthSample truth;
  truth.t_s = t_s;
  truth.speed_mps = 5.0 + 0.5 * t_s;
  truth.engine_speed_radps = 100.0 + 2.0 * t_s;
  truth.engine_torque_nm = 800.0 + 10.0 * t_s;
  truth.engine_friction_torque_nm = 90.0 + 0.5 * t_s;
  truth.accelerator_pedal = 0.3 + 0.01 * t_s;
  truth.gear = 4 + static_cast<int>(t_s / 5.0);
  truth.brake_applied = false;
  truth.clutch_depressed = false;
  return truth;
}

/// Runs bus over [0, duration_s] in ticks of tick_s; on_tick sees each tick's interval and frames.
inline std::vector<CanFrame> run_bus(
    J1939Bus& bus, double duration_s, double tick_s,
    const std::function<void(double, double, const std::vector<CanFrame>&)>& on_tick = {}) {
  std::vector<CanFrame> all;
  std::vector<CanFrame> tick_frames;
  const int ticks = static_cast<int>(duration_s / tick_s + 0.5);
  TruthSample before = ramp_truth(0.0);
  for (int i = 1; i <= ticks; ++i) {
    const TruthSample after = ramp_truth(i * tick_s);
    tick_frames.clear();
    bus.emit(before, after, tick_frames);
    if (on_tick) on_tick(before.t_s, after.t_s, tick_frames);
    all.insert(all.end(), tick_frames.begin(), tick_frames.end());
    before = after;
  }
  return all;
}

}  // namespace wb::test
