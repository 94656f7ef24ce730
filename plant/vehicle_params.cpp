#include "plant/vehicle_params.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/parameter_check.hpp"
#include "core/units.hpp"
#include "core/units.hpp"

namespace wb {

void AxleParams::validate(const std::string& name) const {
  check_range(name + ".position_m", position_m, -30.0, 30.0);
  check_range(name + ".unsprung_mass_kg", unsprung_mass_kg, 1.0, 1e4);
  check_range(name + ".tyres", tyres, 1, 16);
  check_range(name + ".suspension_stiffness_n_per_m", suspension_stiffness_n_per_m, 1e3, 1e8);
  check_range(name + ".suspension_damping_ns_per_m", suspension_damping_ns_per_m, 0.0, 1e7);
  check_range(name + ".tyre_stiffness_n_per_m", tyre_stiffness_n_per_m, 1e4, 1e9);
  check_range(name + ".tyre_damping_ns_per_m", tyre_damping_ns_per_m, 0.0, 1e7);
  check_range(name + ".brake_share", brake_share, 0.0, 1.0);
}

namespace {

// The axles of one unit: each valid, front first, the brake shares adding to one.
void validate_axles(const std::string& unit, const std::vector<AxleParams>& axles, double mass_kg) {
  if (axles.size() < 2) throw InputError(unit + ".axles: the multibody plant needs at least two axles (or stations), front first");
  if (axles.size() > 12) throw InputError(unit + ".axles: " + std::to_string(axles.size()) + " axles; the multibody plant takes at most 12 a unit");
  double unsprung = 0.0, shares = 0.0;
  for (std::size_t i = 0; i < axles.size(); ++i) {
    axles[i].validate(unit + ".axles[" + std::to_string(i) + "]");
    if (i > 0 && !(axles[i].position_m < axles[i - 1].position_m)) {
      throw InputError(unit + ".axles[" + std::to_string(i) + "].position_m: axles are listed front first; " +
                       format_number(axles[i].position_m) + " m is not behind the one before");
    }
    unsprung += axles[i].unsprung_mass_kg;
    shares += axles[i].brake_share;
  }
  if (!(unsprung < mass_kg)) {
    throw InputError(unit + ".axles: the unsprung masses (" + format_number(unsprung) + " kg) leave no sprung body of the " +
                     format_number(mass_kg) + " kg");
  }
  if (std::abs(shares - 1.0) > 1e-9) {
    throw InputError(unit + ".axles: the brake shares add to " + format_number(std::round(shares * 1e9) / 1e9) + ", not 1");
  }
}

}  // namespace

void BodyParams::validate() const {
  check_range("body.mass_kg", mass_kg, 100.0, 200000.0);
  check_range("body.drag_area_m2", drag_area_m2, 0.0, 50.0);
  check_range("body.air_density_kgpm3", air_density_kgpm3, 0.5, 2.0);
  check_range("body.max_brake_force_n", max_brake_force_n, 0.0, 2e6);
  require_in("body.driven_axle_load_share", driven_axle_load_share, Interval::open_closed(0.0, 1.0));
  check_range("body.cg_height_m", cg_height_m, 0.0, 5.0);
  check_range("body.wheelbase_m", wheelbase_m, 0.0, 20.0);
  if (wheelbase_m > 0.0 && wheelbase_m < 0.5) throw InputError("body.wheelbase_m = " + format_number(wheelbase_m) + " is outside [0.5, 20] (0: no load transfer)");
  if (wheelbase_m > 0.0 && !(cg_height_m > 0.0)) throw InputError("body.wheelbase_m: the load transfer needs body.cg_height_m too");
}

void TrailerParams::validate() const {
  check_range("trailer.mass_kg", mass_kg, 100.0, 200000.0);
  check_range("trailer.rolling_resistance_coeff", rolling_resistance_coeff, 0.0, 0.1);
  check_range("trailer.rolling_resistance_per_mps", rolling_resistance_per_mps, 0.0, 0.01);
  check_range("trailer.max_brake_force_n", max_brake_force_n, 0.0, 2e6);
  check_range("trailer.wheel_inertia_kgm2", wheel_inertia_kgm2, 0.0, 1000.0);
  check_range("trailer.coupling_play_m", coupling_play_m, 0.0, 0.2);
  check_range("trailer.coupling_stiffness_n_per_m", coupling_stiffness_n_per_m, 1e3, 1e10);
  check_range("trailer.coupling_damping_ns_per_m", coupling_damping_ns_per_m, 0.0, 1e8);
}

void VehicleParams::validate() const {
  body.validate();
  make_running_gear(running_gear);  // validates it
  driveline.validate();
  if (trailer) trailer->validate();
}

bool VehicleParams::has_multibody_geometry() const {
  return !axles.empty() && body.pitch_radius_of_gyration_m > 0.0 && body.cg_height_m > 0.0 &&
         (!trailer || (!trailer->axles.empty() && trailer->pitch_radius_of_gyration_m > 0.0));
}

void VehicleParams::validate_multibody() const {
  const bool tracks = std::holds_alternative<TracksParams>(running_gear);
  if (!(body.cg_height_m > 0.0)) throw InputError("body.cg_height_m: the multibody plant needs the centre of mass's height");
  check_range("body.pitch_radius_of_gyration_m", body.pitch_radius_of_gyration_m, 0.1, 20.0);
  if (tracks) {
    std::vector<AxleParams> stations = axles;
    for (AxleParams& a : stations) a.brake_share = 1.0 / static_cast<double>(stations.size());  // the sprockets brake the track
    validate_axles("tracks", stations, body.mass_kg);
  } else {
    validate_axles("body", axles, body.mass_kg);
    if (std::count_if(axles.begin(), axles.end(), [](const AxleParams& a) { return a.driven; }) != 1) {
      throw InputError("body.axles: exactly one axle is driven (driven = true)");
    }
  }
  if (trailer) {
    const TrailerParams& t = *trailer;
    check_range("trailer.cg_height_m", t.cg_height_m, 0.1, 5.0);
    check_range("trailer.pitch_radius_of_gyration_m", t.pitch_radius_of_gyration_m, 0.1, 20.0);
    check_range("trailer.kingpin_position_m", t.kingpin_position_m, 0.1, 30.0);
    check_range("trailer.fifth_wheel_position_m", t.fifth_wheel_position_m, -10.0, 10.0);
    check_range("trailer.fifth_wheel_height_m", t.fifth_wheel_height_m, 0.1, 3.0);
    validate_axles("trailer", t.axles, t.mass_kg);
    for (std::size_t i = 0; i < t.axles.size(); ++i) {
      if (t.axles[i].driven) throw InputError("trailer.axles[" + std::to_string(i) + "].driven: a trailer's axles are not driven");
    }
  }
}

double running_gear_radius_m(const RunningGearParams& params) { return make_running_gear(params)->radius_m(); }

double running_gear_inertia_kgm2(const RunningGearParams& params) { return make_running_gear(params)->inertia_kgm2(); }

double calc_startable_grade_rad(const VehicleParams& params) {
  const Driveline driveline(params.driveline);
  const std::unique_ptr<RunningGear> gear = make_running_gear(params.running_gear);
  const double start_speed = params.driveline.clutch ? params.driveline.clutch->launch_speed_radps : 0.0;
  const double input_nm = std::max(0.0, driveline.prime_mover().max_torque_nm(start_speed) -
                                            driveline.accessories().params().base_torque_nm);
  const double force_n = driveline.wheel_torque_nm(input_nm, 1) / gear->radius_m();
  // sin θ + f·cos θ = √(1 + f²)·sin(θ + atan f)
  const double f = gear->resistance_coefficient(0.0, known_surfaces().front());
  const double share = force_n / (params.total_mass_kg() * kGravity * std::sqrt(1.0 + f * f));
  return std::asin(std::min(share, 1.0)) - std::atan(f);
}

}  // namespace wb
