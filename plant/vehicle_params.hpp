#pragma once
/// @file
/// The true vehicle of one run: body, running gear, driveline and, for a combination, its trailer.

#include <optional>

#include "driveline/driveline.hpp"
#include "plant/running_gear.hpp"

namespace wb {

/// The body of the powered unit (the whole vehicle, or the tractor of a combination). SI units.
struct BodyParams {
  double mass_kg = 0.0;                  ///< its mass with its load [kg]
  double drag_area_m2 = 0.0;             ///< C_d·A of the whole vehicle or combination [m²]
  double air_density_kgpm3 = 1.2;        ///< ρ [kg/m³]
  double max_brake_force_n = 0.0;        ///< its service brakes at full demand [N]
  double driven_axle_load_share = 1.0;   ///< share of the vehicle's (or combination's) weight on the driven wheels at rest [-]
  double cg_height_m = 0.0;              ///< centre-of-mass height for the load transfer [m]; 0: none
  double wheelbase_m = 0.0;              ///< wheelbase for the load transfer [m]

  /// Throws InputError naming the first parameter that is NaN or outside its domain.
  void validate() const;
};

/// A semi-trailer on a coupling with play: a second mass that pushes and pulls.
struct TrailerParams {
  double mass_kg = 0.0;                    ///< trailer with its payload [kg]
  double rolling_resistance_coeff = 0.0;   ///< f_0 of its tyres on asphalt [-]
  double rolling_resistance_per_mps = 0.0; ///< f_1 [s/m]
  double max_brake_force_n = 0.0;          ///< its brakes at full demand [N]
  double coupling_play_m = 0.0;            ///< total free travel of the coupling [m] ≥ 0
  double coupling_stiffness_n_per_m = 0.0; ///< stiffness once the play is taken up [N/m] > 0
  double coupling_damping_ns_per_m = 0.0;  ///< damping in contact [N·s/m] ≥ 0

  /// Throws InputError naming the first parameter that is NaN or outside its domain.
  void validate() const;
};

/// Everything a plant needs to know of the true vehicle.
struct VehicleParams {
  BodyParams body;                    ///< body of the powered unit
  RunningGearParams running_gear;     ///< wheels with tyres, or sprockets and tracks
  DrivelineParams driveline;          ///< prime mover to wheels
  std::optional<TrailerParams> trailer;  ///< a semi-trailer, if any

  /// Validates every part.
  void validate() const;
  /// Mass of the vehicle or combination [kg].
  double total_mass_kg() const { return body.mass_kg + (trailer ? trailer->mass_kg : 0.0); }
  /// Brake force of the vehicle or combination at full demand [N].
  double total_brake_force_n() const { return body.max_brake_force_n + (trailer ? trailer->max_brake_force_n : 0.0); }
};

/// Rolling or sprocket radius of a running gear's parameters [m].
double running_gear_radius_m(const RunningGearParams& params);
/// Inertia of a running gear's parameters [kg·m²].
double running_gear_inertia_kgm2(const RunningGearParams& params);

/// Steepest grade the vehicle can start on [rad]: in first gear at full pedal (with a clutch: slipping
/// at launch speed; without: the prime mover's torque at standstill), driving force against weight
/// and rolling resistance on asphalt,
///   F_1 = T_1·i_1·i_0·η_1·η_0 / r = m·g·(sin θ + f·cos θ).
double calc_startable_grade_rad(const VehicleParams& params);

}  // namespace wb
