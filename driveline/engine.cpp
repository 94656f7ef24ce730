#include "driveline/engine.hpp"

#include "core/parameter_check.hpp"

namespace wb {

void EngineParams::validate() const {
  check_table("engine.speed_radps", speed_radps, speed_radps.size(), /* min = */ 0.0);
  check_size("engine.full_load_torque_nm", full_load_torque_nm.size(), speed_radps.size());
  check_values("engine.full_load_torque_nm", full_load_torque_nm, 0.0, 1e5);
  check_values("engine.friction_torque_nm", friction_torque_nm, 0.0, 1e4);
  check_size("engine.friction_torque_nm", friction_torque_nm.size(), speed_radps.size());
  check_range("engine.idle_speed_radps", idle_speed_radps, speed_radps.front(), speed_radps.back());
  check_range("engine.launch_speed_radps", launch_speed_radps, idle_speed_radps, speed_radps.back());
  check_range("engine.inertia_kgm2", inertia_kgm2, 0.0, 100.0);
  check_range("engine.reference_torque_nm", reference_torque_nm, 1.0, 64255.0);
}

Engine::Engine(EngineParams params)
    : params_((params.validate(), std::move(params))),
      full_load_(params_.speed_radps, params_.full_load_torque_nm),
      friction_(params_.speed_radps, params_.friction_torque_nm) {}

double Engine::net_torque(double speed_radps, double pedal) const {
  const double friction = friction_(speed_radps);
  return pedal * (full_load_(speed_radps) + friction) - friction;
}

}  // namespace wb
