#pragma once
/// @file
/// The true vehicle: body and driveline parameters of one run.

#include "driveline/driveline.hpp"

namespace wb {

/// Parameters of the vehicle body and its wheels. SI units.
struct BodyParams {
  double mass_kg = 0.0;                   ///< total mass of the vehicle and its load [kg]
  double rolling_resistance_coeff = 0.0;  ///< C_r, rolling force per normal force [-]
  double drag_area_m2 = 0.0;              ///< C_d·A [m²]
  double air_density_kgpm3 = 1.2;         ///< ρ [kg/m³]
  double wheel_radius_m = 0.0;            ///< dynamic rolling radius [m]
  double wheel_inertia_kgm2 = 0.0;        ///< all wheels, tyres, hubs and axle shafts [kg·m²]
  double max_brake_force_n = 0.0;         ///< service brake force at full demand [N]

  /// Throws InputError naming the first parameter that is NaN or outside its domain.
  void validate() const;
};

/// Everything a plant needs to know of the true vehicle.
struct VehicleParams {
  BodyParams body;            ///< body and wheels
  DrivelineParams driveline;  ///< engine to wheels

  /// Validates body and driveline.
  void validate() const;
};

/// Steepest grade the vehicle can start on [rad]: the launch in first gear at full pedal, clutch
/// slipping at launch speed, balances weight and rolling resistance,
///   F_1 = (T_net(ω_launch, 1) − T_acc)·i_1·i_0·η_1·η_0 / r = m·g·(sin θ + C_r·cos θ).
double calc_startable_grade_rad(const VehicleParams& params);

}  // namespace wb
