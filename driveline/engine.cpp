#include "driveline/engine.hpp"

#include <algorithm>
#include <string>
#include <utility>

#include "core/error.hpp"
#include "core/parameter_check.hpp"
#include "core/units.hpp"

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
  const LinearTable full_load(speed_radps, full_load_torque_nm);
  for (const auto& [speed, what] : {std::pair{idle_speed_radps, "idle"}, std::pair{launch_speed_radps, "launch"}}) {
    if (!(full_load(speed) > 0.0)) {
      throw InputError(std::string("engine.full_load_torque_nm is 0 at the ") + what + " speed (" +
                       format_number(speed / kRpmToRadPerS) + " rpm): the engine could not run there");
    }
  }
  // SPN 513 reports indicated torque (net + friction) in % of the reference torque, up to 125 %: a
  // reference below the map's peak / 1.25 would clip the signal every estimator reads.
  double peak_indicated_nm = 0.0;
  for (std::size_t i = 0; i < speed_radps.size(); ++i) {
    peak_indicated_nm = std::max(peak_indicated_nm, full_load_torque_nm[i] + friction_torque_nm[i]);
  }
  if (peak_indicated_nm > kMaxReportedTorqueShare * reference_torque_nm) {
    throw InputError("engine.reference_torque_nm = " + format_number(reference_torque_nm) + " N·m: the map's indicated " +
                     "torque (full load + friction) reaches " + format_number(peak_indicated_nm) + " N·m, beyond the " +
                     "125 % that J1939 SPN 513 can report; give at least " +
                     format_number(peak_indicated_nm / kMaxReportedTorqueShare) + " N·m");
  }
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
