#include "driveline/driveline.hpp"

#include <algorithm>
#include <string>

#include "core/error.hpp"
#include "core/parameter_check.hpp"
#include "core/units.hpp"

namespace wb {

std::unique_ptr<PrimeMover> make_prime_mover(const PrimeMoverParams& params) {
  struct Build {
    std::unique_ptr<PrimeMover> operator()(const DieselEngineParams& p) const { return std::make_unique<DieselEngine>(p); }
    std::unique_ptr<PrimeMover> operator()(const ElectricMotorParams& p) const { return std::make_unique<ElectricMotor>(p); }
  };
  return std::visit(Build{}, params);
}

void DrivelineParams::validate() const {
  const std::unique_ptr<PrimeMover> mover = make_prime_mover(prime_mover);  // validates it
  gearbox.validate();
  check_range("final_drive.ratio", final_drive_ratio, 0.1, 50.0);
  check_range("final_drive.efficiency", final_drive_efficiency, 0.5, 1.0);
  check_range("shafts.stiffness_nm_per_rad", shafts.stiffness_nm_per_rad, 0.0, 1e9);
  check_range("shafts.damping_nms_per_rad", shafts.damping_nms_per_rad, 0.0, 1e8);
  accessories.validate();
  const double idle = mover->idle_speed_radps();
  if (clutch) {
    check_range("clutch.launch_speed_radps", clutch->launch_speed_radps, std::max(idle, 1e-3), 1e4);
    if (!(mover->max_torque_nm(clutch->launch_speed_radps) > 0.0)) {
      throw InputError("clutch.launch_speed_rpm = " + format_number(exact_in_units(clutch->launch_speed_radps, kRpmToRadPerS)) +
                       " rpm is where the engine gives no full-load torque: it could not launch");
    }
  }
  if (idle > 0.0 && accessories.peak_torque_nm() >= mover->max_torque_nm(idle)) {
    throw InputError("the accessories take up to " + format_number(accessories.peak_torque_nm()) + " N·m at once, not below the " +
                     "full-load torque at idle (" + format_number(mover->max_torque_nm(idle)) + " N·m): the engine could not idle with them");
  }
  if (retarder) {
    check_range("retarder.max_torque_nm", retarder->max_torque_nm, 0.0, 1e5);
    check_range("retarder.full_torque_speed_radps", retarder->full_torque_speed_radps, 1e-3, 1e4);
  }
  if (regen) {
    if (!std::holds_alternative<ElectricMotorParams>(prime_mover)) {
      throw InputError("regen: regenerative braking needs an electric motor; this vehicle has an engine");
    }
    check_range("regen.coast_torque_nm", regen->coast_torque_nm, 0.0, 1e5);
    check_range("regen.cutoff_speed_mps", regen->cutoff_speed_mps, 0.0, 50.0);
    require_in("regen.full_speed_mps", regen->full_speed_mps, Interval::open_closed(regen->cutoff_speed_mps, 60.0));
  }
}

Driveline::Driveline(DrivelineParams params)
    : params_((params.validate(), std::move(params))),
      prime_mover_(make_prime_mover(params_.prime_mover)),
      gearbox_(params_.gearbox),
      accessories_(params_.accessories) {}

double Driveline::wheel_torque_nm(double input_torque_nm, int gear) const {
  const double eta = efficiency(gear);
  return input_torque_nm * overall_ratio(gear) * (input_torque_nm >= 0.0 ? eta : 1.0 / eta);
}

double Driveline::input_torque_nm(double wheel_torque_nm, int gear) const {
  const double eta = efficiency(gear);
  return wheel_torque_nm / overall_ratio(gear) * (wheel_torque_nm >= 0.0 ? 1.0 / eta : eta);
}

double Driveline::retarder_capacity_nm(double wheel_speed_radps) const {
  if (!params_.retarder) return 0.0;
  const RetarderParams& r = *params_.retarder;
  const double output_speed = std::abs(wheel_speed_radps) * params_.final_drive_ratio;
  const double share = std::min(1.0, output_speed / r.full_torque_speed_radps);
  return r.max_torque_nm * share * share * params_.final_drive_ratio / params_.final_drive_efficiency;
}

double Driveline::regen_share(double speed_mps) const {
  if (!params_.regen) return 0.0;
  const RegenParams& r = *params_.regen;
  return std::clamp((speed_mps - r.cutoff_speed_mps) / (r.full_speed_mps - r.cutoff_speed_mps), 0.0, 1.0);
}

}  // namespace wb
