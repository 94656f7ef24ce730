#pragma once
/// @file
/// The true vehicle of one run: body, running gear, driveline and, for a combination, its trailer.

#include <optional>
#include <string>
#include <vector>

#include "driveline/driveline.hpp"
#include "plant/running_gear.hpp"

namespace wb {

/// An axle on its suspension, or a tracked vehicle's road-wheel station: what the multibody plant
/// needs of it. SI units.
struct AxleParams {
  double position_m = 0.0;                   ///< ahead of the sprung body's centre of mass (behind: negative) [m]
  double unsprung_mass_kg = 0.0;             ///< axle, wheels and brakes; a station's road wheels and arms [kg] > 0
  int tyres = 2;                             ///< tyres on it (they share the wheels' inertia and the tyre model's load)
  double suspension_stiffness_n_per_m = 0.0; ///< its springs together [N/m] > 0 (torsion bars: at the wheel)
  double suspension_damping_ns_per_m = 0.0;  ///< its dampers together [N·s/m] ≥ 0
  double tyre_stiffness_n_per_m = 0.0;       ///< vertical stiffness of its tyres together (road wheels on the track) [N/m] > 0
  double tyre_damping_ns_per_m = 0.0;        ///< their vertical damping [N·s/m] ≥ 0
  bool driven = false;                       ///< the driveline drives it (wheels; the sprockets drive a track)
  double brake_share = 0.0;                  ///< its share of the unit's service brakes [0, 1] (wheels)

  /// Throws InputError naming `name`'s first parameter outside its domain.
  void validate(const std::string& name) const;
};

/// The body of the powered unit (the whole vehicle, or the tractor of a combination). SI units.
struct BodyParams {
  double mass_kg = 0.0;                  ///< its mass with its load [kg]
  double drag_area_m2 = 0.0;             ///< C_d·A of the whole vehicle or combination [m²]
  double air_density_kgpm3 = 1.2;        ///< ρ [kg/m³]
  double max_brake_force_n = 0.0;        ///< its service brakes at full demand [N]
  double driven_axle_load_share = 1.0;   ///< share of the vehicle's (or combination's) weight on the driven wheels at rest [-]
  double cg_height_m = 0.0;              ///< centre-of-mass height above the road at rest [m] (the sprung body's, for the multibody plant)
  double wheelbase_m = 0.0;              ///< wheelbase for the longitudinal plant's load transfer onto the driven axle [m]; 0: none
  double pitch_radius_of_gyration_m = 0.0;  ///< of the sprung body about its centre of mass (multibody) [m]

  /// Throws InputError naming the first parameter that is NaN or outside its domain.
  void validate() const;
};

/// A semi-trailer on a coupling with play: a second mass that pushes and pulls.
struct TrailerParams {
  double mass_kg = 0.0;                    ///< trailer with its payload [kg]
  double rolling_resistance_coeff = 0.0;   ///< f_0 of its tyres on asphalt [-]
  double rolling_resistance_per_mps = 0.0; ///< f_1 [s/m]
  double max_brake_force_n = 0.0;          ///< its brakes at full demand [N]
  double wheel_inertia_kgm2 = 0.0;         ///< all its wheels, tyres and hubs [kg·m²]
  double coupling_play_m = 0.0;            ///< total free travel of the coupling [m] ≥ 0
  double coupling_stiffness_n_per_m = 0.0; ///< stiffness once the play is taken up [N/m] > 0
  double coupling_damping_ns_per_m = 0.0;  ///< damping in contact [N·s/m] ≥ 0
  // Multibody geometry: the trailer's body, its axles and where it couples.
  double cg_height_m = 0.0;                ///< its sprung body's centre of mass above the road at rest [m]
  double pitch_radius_of_gyration_m = 0.0; ///< of its sprung body [m]
  double kingpin_position_m = 0.0;         ///< kingpin ahead of its centre of mass [m] > 0
  double fifth_wheel_position_m = 0.0;     ///< fifth wheel ahead of the tractor body's centre of mass [m]
  double fifth_wheel_height_m = 0.0;       ///< fifth wheel's plate above the road at rest [m]
  std::vector<AxleParams> axles;           ///< its axles, front first

  /// Throws InputError naming the first parameter that is NaN or outside its domain.
  void validate() const;
};

/// Everything a plant needs to know of the true vehicle.
struct VehicleParams {
  BodyParams body;                    ///< body of the powered unit
  RunningGearParams running_gear;     ///< wheels with tyres, or sprockets and tracks
  DrivelineParams driveline;          ///< prime mover to wheels
  std::optional<TrailerParams> trailer;  ///< a semi-trailer, if any
  std::vector<AxleParams> axles;      ///< axles (tracks: road-wheel stations), front first (multibody)

  /// Validates every part.
  void validate() const;
  /// Mass of the vehicle or combination [kg].
  double total_mass_kg() const { return body.mass_kg + (trailer ? trailer->mass_kg : 0.0); }
  /// True when the file gives what the multibody plant needs (axles, pitch inertia, a trailer's geometry).
  bool has_multibody_geometry() const;
  /// Throws InputError naming what the multibody plant lacks or cannot build: no axles, a sprung mass
  /// not above zero, brake shares that do not add up, no driven axle on wheels, ...
  void validate_multibody() const;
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
