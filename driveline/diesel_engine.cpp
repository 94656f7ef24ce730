#include "driveline/diesel_engine.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.hpp"
#include "core/parameter_check.hpp"
#include "core/units.hpp"

namespace wb {

void DieselEngineParams::validate() const {
  check_table("engine.speed_radps", speed_radps, speed_radps.size(), /* min = */ 0.0);
  check_size("engine.full_load_torque_nm", full_load_torque_nm.size(), speed_radps.size());
  check_values("engine.full_load_torque_nm", full_load_torque_nm, 0.0, 1e5);
  check_values("engine.friction_torque_nm", friction_torque_nm, 0.0, 1e4);
  check_size("engine.friction_torque_nm", friction_torque_nm.size(), speed_radps.size());
  check_range("engine.idle_speed_radps", idle_speed_radps, speed_radps.front(), speed_radps.back());
  check_range("engine.governor_band_radps", governor_band_radps, 0.0, speed_radps.back());
  check_range("engine.torque_lag_s", torque_lag_s, 0.0, 5.0);
  check_range("engine.inertia_kgm2", inertia_kgm2, 0.0, 100.0);
  check_range("engine.reference_torque_nm", reference_torque_nm, 1.0, 64255.0);
  const LinearTable full_load(speed_radps, full_load_torque_nm);
  if (!(full_load(idle_speed_radps) > 0.0)) {
    throw InputError("engine.full_load_torque_nm is 0 at the idle speed (" +
                     format_number(exact_in_units(idle_speed_radps, kRpmToRadPerS)) + " rpm): the engine could not run there");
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

DieselEngine::DieselEngine(DieselEngineParams params)
    : params_((params.validate(), std::move(params))),
      full_load_(params_.speed_radps, params_.full_load_torque_nm),
      friction_(params_.speed_radps, params_.friction_torque_nm) {}

double DieselEngine::shaft_torque_nm(double speed_radps, double demand) const {
  const double band = params_.governor_band_radps;
  const double governor = band > 0.0 ? std::clamp((params_.idle_speed_radps + band - speed_radps) / band, 0.0, 1.0) : 0.0;
  if (std::isnan(speed_radps)) return speed_radps;
  const LinearTable::Position at = full_load_.locate(speed_radps);  // both maps share their breakpoints
  const double friction = friction_.at(at);
  return std::max(demand, governor) * (full_load_.at(at) + friction) - friction;
}

double DieselEngine::internal_loss_torque_nm(double speed_radps, double /*shaft_torque_nm*/) const {
  return friction_(speed_radps);
}

}  // namespace wb
