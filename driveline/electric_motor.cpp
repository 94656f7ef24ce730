#include "driveline/electric_motor.hpp"

#include <algorithm>
#include <cmath>

#include "core/parameter_check.hpp"

namespace wb {
namespace {

// Torque within a peak torque and a peak power: the constant-torque region, then constant power.
double envelope(double speed_radps, double torque_nm, double power_w) {
  const double speed = std::abs(speed_radps);
  return speed * torque_nm > power_w ? power_w / speed : torque_nm;
}

}  // namespace

void ElectricMotorParams::validate() const {
  check_range("motor.peak_torque_nm", peak_torque_nm, 1.0, 1e5);
  check_range("motor.peak_power_w", peak_power_w, 1.0, 1e7);
  check_range("motor.regen_peak_torque_nm", regen_peak_torque_nm, 0.0, 1e5);
  check_range("motor.regen_peak_power_w", regen_peak_power_w, 0.0, 1e7);
  check_range("motor.max_speed_radps", max_speed_radps, 1.0, 1e5);
  check_table("motor.efficiency_speed_radps", efficiency_speed_radps, efficiency_speed_radps.size(), 0.0);
  check_size("motor.efficiency", efficiency.size(), efficiency_speed_radps.size());
  check_values("motor.efficiency", efficiency, 0.5, 1.0);
  check_range("motor.torque_lag_s", torque_lag_s, 0.0, 5.0);
  check_range("motor.inertia_kgm2", inertia_kgm2, 0.0, 100.0);
}

ElectricMotor::ElectricMotor(ElectricMotorParams params)
    : params_((params.validate(), std::move(params))), efficiency_(params_.efficiency_speed_radps, params_.efficiency) {}

double ElectricMotor::shaft_torque_nm(double speed_radps, double demand) const {
  if (std::abs(speed_radps) >= params_.max_speed_radps) return 0.0;
  return demand * envelope(speed_radps, params_.peak_torque_nm, params_.peak_power_w);
}

double ElectricMotor::internal_loss_torque_nm(double speed_radps, double shaft_torque_nm) const {
  const double eta = efficiency_(std::abs(speed_radps));
  // Driving, T_em = T/η; generating, T_em = T·η (|T_em| < |T|): T_em − T either way.
  return shaft_torque_nm >= 0.0 ? shaft_torque_nm * (1.0 / eta - 1.0) : shaft_torque_nm * (eta - 1.0);
}

double ElectricMotor::regen_capacity_nm(double speed_radps) const {
  if (std::abs(speed_radps) >= params_.max_speed_radps) return 0.0;
  return envelope(speed_radps, params_.regen_peak_torque_nm, params_.regen_peak_power_w);
}

}  // namespace wb
