#include "driveline/driveline.hpp"

#include <algorithm>

#include "core/error.hpp"
#include "core/parameter_check.hpp"

namespace wb {

void DrivelineParams::validate() const {
  engine.validate();
  gearbox.validate();
  check_range("final_drive.ratio", final_drive_ratio, 0.1, 50.0);
  check_range("final_drive.efficiency", final_drive_efficiency, 0.5, 1.0);
  check_range("accessory_torque_nm", accessory_torque_nm, 0.0, 1e4);
  const double idle_torque_nm = Engine(engine).full_load_torque(engine.idle_speed_radps);
  if (accessory_torque_nm >= idle_torque_nm) {
    throw InputError("accessory_torque_nm = " + format_number(accessory_torque_nm) + " N·m is not below the full-load " +
                     "torque at idle (" + format_number(idle_torque_nm) + " N·m): the engine could not idle with its accessories");
  }
}

Driveline::Driveline(DrivelineParams params)
    : params_((params.validate(), std::move(params))), engine_(params_.engine), gearbox_(params_.gearbox) {}

DrivelineOutput Driveline::evaluate(ClutchState clutch, int gear, double wheel_speed_radps, double pedal) const {
  DrivelineOutput out;
  const double accessory = params_.accessory_torque_nm;
  if (clutch == ClutchState::kOpen || gear == 0) {
    out.engine_speed_radps = params_.engine.idle_speed_radps;
    if (gearbox_.shifting()) {  // the driver matches revs to the gear being engaged
      out.engine_speed_radps = std::max(out.engine_speed_radps, wheel_speed_radps * overall_ratio(gearbox_.target()));
    }
    out.engine_torque_nm = accessory;
    return out;
  }
  const double ratio = overall_ratio(gear);
  const double eta = efficiency(gear);
  if (clutch == ClutchState::kSlipping) {
    out.engine_speed_radps = params_.engine.launch_speed_radps;
    out.engine_torque_nm = engine_.net_torque(out.engine_speed_radps, pedal);
    out.wheel_torque_nm = std::max(0.0, out.engine_torque_nm - accessory) * ratio * eta;
    out.reflected_inertia_kgm2 = params_.gearbox.inertia_kgm2 * ratio * ratio;
    return out;
  }
  out.engine_speed_radps = wheel_speed_radps * ratio;
  out.engine_torque_nm = engine_.net_torque(out.engine_speed_radps, pedal);
  const double input_torque = out.engine_torque_nm - accessory;
  out.wheel_torque_nm = input_torque * ratio * (input_torque >= 0.0 ? eta : 1.0 / eta);
  out.reflected_inertia_kgm2 = (params_.engine.inertia_kgm2 + params_.gearbox.inertia_kgm2) * ratio * ratio;
  return out;
}

}  // namespace wb
