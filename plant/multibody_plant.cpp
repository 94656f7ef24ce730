#include "plant/multibody_plant.hpp"

// Simbody stays in this file (DESIGN.md: no `using namespace SimTK`, and its headers near nothing
// else). Eigen solves with the mass matrix Simbody gives.
#include <Simbody.h>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/error.hpp"
#include "core/parameter_check.hpp"
#include "core/units.hpp"
#include "plant/road_position.hpp"

namespace wb {
namespace {

constexpr std::uint32_t kRootStandstill = 0;
constexpr std::uint32_t kRootBreakaway = 1;
constexpr std::uint32_t kRootClutchLock = 2;
constexpr std::uint32_t kRootEngineIdle = 3;
constexpr std::uint32_t kRootCouplingEnter = 4;
constexpr std::uint32_t kRootCouplingLeave = 5;
constexpr std::size_t kRootCount = 6;
constexpr double kMaxStepPhase = 0.5;       // as the longitudinal plant: |λ·h| of an oscillating mode
constexpr double kRollingSpeed_mps = 0.1;   // rolling resistance regularised below this speed
constexpr double kAnchorDampingRatio = 0.7; // a held contact's damper against its stiffness
constexpr double kNegligibleSpan_s = 1e-9;
// Capacities of the right-hand side's scratch arrays (no allocation in it): the units, their axles
// and the generalized coordinates of the largest vehicle a file can give.
constexpr std::size_t kMaxUnits = 2;
constexpr std::size_t kMaxAxles = 24;
constexpr int kMaxCoordinates = static_cast<int>(3 * kMaxUnits + kMaxAxles);
using Coordinates = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxCoordinates, 1>;

bool fired(const AdvanceOutcome& outcome, std::uint32_t root) { return (outcome.events >> root & 1u) != 0; }

struct Vec2 {
  double x = 0.0, y = 0.0;
};
Vec2 operator+(Vec2 a, Vec2 b) { return {a.x + b.x, a.y + b.y}; }
Vec2 operator-(Vec2 a, Vec2 b) { return {a.x - b.x, a.y - b.y}; }
Vec2 operator*(double k, Vec2 a) { return {k * a.x, k * a.y}; }
double dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }
double cross(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }
Vec2 rotate(double c, double s, Vec2 v) { return {c * v.x - s * v.y, s * v.x + c * v.y}; }
Vec2 perp(Vec2 v) { return {-v.y, v.x}; }  // ω × v for a unit rotation rate about Z

// Loads of a rigid body on linear supports at positions a_i (ahead of its centre of mass) with
// stiffnesses k_i, carrying W down at the centre of mass and a moment M_ext: the compatible solution
// of a body that heaves z and pitches β, S_i = k_i·(z + a_i·β) (for two supports, the statics alone).
std::vector<double> support_loads(const std::vector<double>& a, const std::vector<double>& k, double weight_n, double moment_nm) {
  double k0 = 0.0, k1 = 0.0, k2 = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    k0 += k[i];
    k1 += k[i] * a[i];
    k2 += k[i] * a[i] * a[i];
  }
  const double det = k0 * k2 - k1 * k1;
  const double z = (weight_n * k2 - moment_nm * k1) / det, beta = (k0 * moment_nm - k1 * weight_n) / det;
  std::vector<double> loads;
  for (std::size_t i = 0; i < a.size(); ++i) loads.push_back(k[i] * (z + a[i] * beta));
  return loads;
}

double series(double a, double b) { return a * b / (a + b); }

}  // namespace

// The bodies in Simbody, and what the plant knows of each axle, unit and traction group.
struct MultibodyPlant::Model {
  struct Axle {
    AxleParams p;
    int unit = 0;
    int q = 0;                 // index of its slider coordinate in y (its speed at nq + q)
    double depth_m = 0.0;      // its centre below the body's centre of mass at q = 0
    double preload_n = 0.0;    // S_0: the spring's static load
    double free_radius_m = 0.0;
    double static_load_n = 0.0;
    double tyre_scale = 1.0;   // its tyres over the driven axle's: the tyre model's load and force
    double rolling_coeff = 0.0, rolling_per_mps = 0.0;  // the trailer's own tyres
    double hold_stiffness = 0.0, hold_damping = 0.0;    // at rest: the tyre's longitudinal stiffness, a damper
    bool trailer = false;
    mutable double road_s = 0.0;  // last distance under it: the next search starts there
  };
  struct Unit {
    int q = 0;                 // first of its Planar coordinates (φ, X, Y) in y
    double sprung_kg = 0.0;
    double cg_height_m = 0.0;
  };
  struct Group {
    std::vector<int> axles;
    double inertia_kgm2 = 0.0; // the wheels' (or sprockets' and track's) own
    bool driven = false;
    int omega = 0, kappa = 0;  // indices in y
    double stiffness_n = 0.0;  // C: force per unit slip at its static load
  };

  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter{system};
  SimTK::State state;
  std::vector<Unit> units;
  std::vector<Axle> axles;
  std::vector<Group> groups;
  int nq = 0;
  int lag = -1, input = -1, twist = -1, energy = -1;
  std::size_t count = 0;
  bool tracks = false;
  double radius_m = 0.0;
  double relaxation_m = 0.0;
  double kingpin_load_n = 0.0;
  Vec2 fifth_wheel, kingpin;   // in the tractor's and the trailer's body frames
  std::vector<double> anchors;  // at rest: where each contact is held
  double fixed_rate = 0.0;      // fastest mode that does not depend on the state
  // Simbody's M and C at the last refresh.
  mutable Eigen::MatrixXd mass;
  mutable Eigen::MatrixXd inverse_mass;  // M⁻¹, once per refresh: the stages only multiply by it
  mutable Coordinates bias;
};

struct MultibodyPlant::Evaluation {
  double speed = 0.0, accel = 0.0, specific_force = 0.0, grade_rad = 0.0, distance = 0.0;
  double wheel_speed = 0.0, input_speed = 0.0, pm_speed = 0.0, pm_torque = 0.0, wheel_torque = 0.0;
  double retarder_n = 0.0, regen_n = 0.0, friction_n = 0.0, coupling_n = 0.0;
  double drive_n = 0.0, hold_n = 0.0, grade_force_n = 0.0;
  double rolling_coeff_normal_n = 0.0;  // Σ f_i·N_i of the contacts: the truth's rolling resistance [N]
  double spring_energy_j = 0.0;  // suspension (with its preload), tyres, coupling, held contacts
  std::array<AxleState, kMaxAxles> axles{};
  std::array<double, kMaxStates> ydot{};
};

MultibodyPlant::MultibodyPlant(const VehicleParams& params, const Road& road, const PlantOptions& options)
    : params_((params.validate(), params)),
      options_(options),
      road_(road),
      running_gear_(make_running_gear(params_.running_gear)),
      powertrain_(params_.driveline, options.model == DrivelineModel::kFull, options.model == DrivelineModel::kFull,
                  running_gear_->radius_m()),
      model_(std::make_unique<Model>()),
      integrator_(*this) {
  if (!params_.has_multibody_geometry()) {
    throw InputError("the multibody fidelity needs the vehicle's axles ([[vehicle.axles]] or [[vehicle.tracks.road_wheels]]), "
                     "body.cg_height_m and body.pitch_radius_of_gyration_m (and the trailer's)");
  }
  params_.validate_multibody();
  Model& m = *model_;
  m.tracks = std::holds_alternative<TracksParams>(params_.running_gear);
  if (!m.tracks && !std::get<WheelsParams>(params_.running_gear).tyre) {
    throw InputError("the multibody fidelity needs the tyres' slip model ([vehicle.wheels.tyre])");
  }
  m.radius_m = running_gear_->radius_m();
  m.relaxation_m = m.tracks ? std::get<TracksParams>(params_.running_gear).traction_relaxation_length_m
                            : running_gear_->relaxation_length_m();

  // Design statics on a level road: the trailer's supports (its axles and the kingpin), then the
  // tractor's axles carrying its own weight and the kingpin load at the fifth wheel.
  const auto unit_loads = [&](const std::vector<AxleParams>& axles, double sprung_kg, std::vector<double> extra_a,
                              std::vector<double> extra_k, double extra_load_n, double extra_at_m) {
    std::vector<double> a = std::move(extra_a), k = std::move(extra_k);
    for (const AxleParams& x : axles) {
      a.push_back(x.position_m);
      k.push_back(series(x.suspension_stiffness_n_per_m, x.tyre_stiffness_n_per_m));
    }
    return support_loads(a, k, sprung_kg * kGravity + extra_load_n, extra_load_n * extra_at_m);
  };
  const auto sprung = [](double mass, const std::vector<AxleParams>& axles) {
    double unsprung = 0.0;
    for (const AxleParams& a : axles) unsprung += a.unsprung_mass_kg;
    return mass - unsprung;
  };
  std::vector<double> trailer_loads;
  if (params_.trailer) {
    const TrailerParams& t = *params_.trailer;
    trailer_loads = unit_loads(t.axles, sprung(t.mass_kg, t.axles), {t.kingpin_position_m}, {t.coupling_stiffness_n_per_m}, 0.0, 0.0);
    m.kingpin_load_n = trailer_loads.front();
    trailer_loads.erase(trailer_loads.begin());
  }
  const double fifth_wheel_at = params_.trailer ? params_.trailer->fifth_wheel_position_m : 0.0;
  const std::vector<double> tractor_loads =
      unit_loads(params_.axles, sprung(params_.body.mass_kg, params_.axles), {}, {}, m.kingpin_load_n, fifth_wheel_at);

  // Simbody: each unit's body on a Planar mobilizer, its axles on Sliders along the body's vertical.
  const SimTK::Rotation vertical(SimTK::Pi / 2, SimTK::ZAxis);  // a Slider moves along its frame's x
  int driven_tyres = 0;
  for (const AxleParams& a : params_.axles) driven_tyres += a.driven ? a.tyres : 0;
  const auto add_unit = [&](double mass_kg, double gyration_m, double cg_height_m,
                            const std::vector<AxleParams>& axles, const std::vector<double>& loads, bool trailer) {
    const double sprung_kg = sprung(mass_kg, axles);
    const double pitch_inertia = sprung_kg * gyration_m * gyration_m;
    SimTK::Body::Rigid body(SimTK::MassProperties(sprung_kg, SimTK::Vec3(0), SimTK::Inertia(pitch_inertia, pitch_inertia, pitch_inertia)));
    SimTK::MobilizedBody::Planar planar(m.matter.Ground(), SimTK::Transform(), body, SimTK::Transform());
    m.units.push_back({static_cast<int>(planar.getMobilizedBodyIndex()), sprung_kg, cg_height_m});
    for (std::size_t i = 0; i < axles.size(); ++i) {
      Model::Axle x;
      x.p = axles[i];
      x.unit = static_cast<int>(m.units.size()) - 1;
      x.depth_m = cg_height_m - m.radius_m;
      x.preload_n = loads[i];
      x.static_load_n = loads[i] + axles[i].unsprung_mass_kg * kGravity;
      x.free_radius_m = m.radius_m + x.static_load_n / axles[i].tyre_stiffness_n_per_m;
      x.tyre_scale = m.tracks ? 1.0 : static_cast<double>(axles[i].tyres) / driven_tyres;
      x.trailer = trailer;
      if (trailer) {
        x.rolling_coeff = params_.trailer->rolling_resistance_coeff;
        x.rolling_per_mps = params_.trailer->rolling_resistance_per_mps;
      }
      const double unit_inertia = 0.1;  // the axle turns with its body: a token inertia of its own
      SimTK::Body::Rigid axle_body(SimTK::MassProperties(x.p.unsprung_mass_kg, SimTK::Vec3(0),
                                                         SimTK::Inertia(unit_inertia, unit_inertia, unit_inertia)));
      SimTK::MobilizedBody::Slider slider(planar, SimTK::Transform(vertical, SimTK::Vec3(x.p.position_m, -x.depth_m, 0)), axle_body,
                                          SimTK::Transform(vertical));
      x.q = static_cast<int>(slider.getMobilizedBodyIndex());  // replaced by the coordinate index below
      m.axles.push_back(x);
    }
  };
  add_unit(params_.body.mass_kg, params_.body.pitch_radius_of_gyration_m, params_.body.cg_height_m, params_.axles, tractor_loads, false);
  if (params_.trailer) {
    const TrailerParams& t = *params_.trailer;
    add_unit(t.mass_kg, t.pitch_radius_of_gyration_m, t.cg_height_m, t.axles, trailer_loads, true);
    m.fifth_wheel = {t.fifth_wheel_position_m, t.fifth_wheel_height_m - params_.body.cg_height_m};
    m.kingpin = {t.kingpin_position_m, t.fifth_wheel_height_m - t.cg_height_m};
  }
  m.state = m.system.realizeTopology();
  m.system.realizeModel(m.state);
  // Coordinates: Simbody's Q (and U, in the same order: every mobilizer here has q̇ = u) first in y.
  m.nq = m.state.getNQ();
  WB_CHECK(m.state.getNU() == m.nq, "a planar tree of Planar and Slider mobilizers has as many speeds as coordinates");
  for (Model::Unit& u : m.units) {
    u.q = static_cast<int>(m.matter.getMobilizedBody(SimTK::MobilizedBodyIndex(u.q)).getFirstQIndex(m.state));
  }
  for (Model::Axle& x : m.axles) {
    x.q = static_cast<int>(m.matter.getMobilizedBody(SimTK::MobilizedBodyIndex(x.q)).getFirstQIndex(m.state));
  }
  m.count = static_cast<std::size_t>(2 * m.nq);

  // Traction groups: each wheeled axle its own, or the whole track; then the powertrain's states.
  const auto take = [&m](int& index) {
    index = static_cast<int>(m.count);
    ++m.count;
  };
  double total_tyres = 0.0;
  for (const AxleParams& a : params_.axles) total_tyres += a.tyres;
  if (m.tracks) {
    Model::Group g;
    for (std::size_t i = 0; i < m.axles.size(); ++i) {
      g.axles.push_back(static_cast<int>(i));
      g.stiffness_n += std::get<TracksParams>(params_.running_gear).traction_slip_stiffness * m.axles[i].static_load_n;
    }
    g.inertia_kgm2 = running_gear_->inertia_kgm2();
    g.driven = true;
    m.groups.push_back(g);
  } else {
    const MagicFormulaTyreParams& tyre = *std::get<WheelsParams>(params_.running_gear).tyre;
    double trailer_tyres = 0.0;
    if (params_.trailer) {
      for (const AxleParams& a : params_.trailer->axles) trailer_tyres += a.tyres;
    }
    const double trailer_inertia_per_tyre = params_.trailer ? params_.trailer->wheel_inertia_kgm2 / trailer_tyres : 0.0;
    for (std::size_t i = 0; i < m.axles.size(); ++i) {
      Model::Axle& x = m.axles[i];
      Model::Group g;
      g.axles = {static_cast<int>(i)};
      g.inertia_kgm2 = x.trailer ? trailer_inertia_per_tyre * x.p.tyres : running_gear_->inertia_kgm2() * x.p.tyres / total_tyres;
      g.driven = x.p.driven;
      g.stiffness_n = tyre.slip_stiffness_per_load * x.static_load_n;
      m.groups.push_back(g);
    }
  }
  for (std::size_t gi = 0; gi < m.groups.size(); ++gi) {
    const Model::Group& g = m.groups[gi];
    take(m.groups[gi].omega);
    take(m.groups[gi].kappa);
    double group_load = 0.0;
    for (int a : g.axles) group_load += m.axles[static_cast<std::size_t>(a)].static_load_n;
    for (int a : g.axles) {
      Model::Axle& x = m.axles[static_cast<std::size_t>(a)];
      // held, a contact is the tyre's (track's) longitudinal spring C/σ with a damper of ζ = 0.7
      x.hold_stiffness = g.stiffness_n / m.relaxation_m * x.static_load_n / group_load;
      x.hold_damping = 2.0 * kAnchorDampingRatio * std::sqrt(x.hold_stiffness * x.static_load_n / kGravity);
    }
  }
  if (powertrain_.lagged()) take(m.lag);
  if (powertrain_.compliant(PowertrainMode{1, ClutchState::kLocked})) {
    take(m.input);
    take(m.twist);
  }
  if (options_.track_energy) {
    m.energy = static_cast<int>(m.count);
    m.count += kEnergyLedgerTerms;
  }
  WB_CHECK(m.count <= kMaxStates, "the multibody plant has more states than the integrator holds");
  WB_CHECK(m.axles.size() <= kMaxAxles && m.nq <= kMaxCoordinates, "more axles than the multibody plant holds");
  m.anchors.assign(m.axles.size(), 0.0);

  // Modes that do not depend on the state: each axle's hop on its tyre and spring, each group's
  // wheel spin against its tyre's slip (√(r²·C/(J·σ))), the coupling.
  for (const Model::Axle& x : m.axles) {
    m.fixed_rate = std::max(m.fixed_rate, mode_step_rate((x.p.tyre_stiffness_n_per_m + x.p.suspension_stiffness_n_per_m) / x.p.unsprung_mass_kg,
                                                         (x.p.tyre_damping_ns_per_m + x.p.suspension_damping_ns_per_m) / x.p.unsprung_mass_kg));
  }
  for (const Model::Group& g : m.groups) {
    m.fixed_rate = std::max(m.fixed_rate, std::sqrt(m.radius_m * m.radius_m * g.stiffness_n / (g.inertia_kgm2 * m.relaxation_m)));
  }
  if (params_.trailer) {
    const TrailerParams& t = *params_.trailer;
    const double inverse = 1.0 / m.units[0].sprung_kg + 1.0 / m.units[1].sprung_kg;
    m.fixed_rate = std::max(m.fixed_rate, mode_step_rate(t.coupling_stiffness_n_per_m * inverse, t.coupling_damping_ns_per_m * inverse));
  }
  reset(0.0, 0.0, 0.0);
}

MultibodyPlant::~MultibodyPlant() = default;

std::size_t MultibodyPlant::state_count() const { return model_->count; }
std::size_t MultibodyPlant::root_count() const { return kRootCount; }

void MultibodyPlant::refresh_inertia(const double* y) const {
  Model& m = *model_;
  SimTK::Vector& q = m.state.updQ();
  SimTK::Vector& u = m.state.updU();
  for (int i = 0; i < m.nq; ++i) {
    q[i] = y[i];
    u[i] = y[m.nq + i];
  }
  m.system.realize(m.state, SimTK::Stage::Velocity);
  SimTK::Matrix mass;
  m.matter.calcM(m.state, mass);
  m.mass.resize(m.nq, m.nq);
  for (int r = 0; r < m.nq; ++r) {
    for (int c = 0; c < m.nq; ++c) m.mass(r, c) = mass(r, c);
  }
  m.inverse_mass = m.mass.llt().solve(Eigen::MatrixXd::Identity(m.nq, m.nq));
  const SimTK::Vector zero(m.nq, 0.0);
  const SimTK::Vector_<SimTK::SpatialVec> no_forces(m.matter.getNumBodies(), SimTK::SpatialVec(SimTK::Vec3(0), SimTK::Vec3(0)));
  SimTK::Vector residual;
  m.matter.calcResidualForceIgnoringConstraints(m.state, zero, no_forces, zero, residual);
  m.bias.resize(m.nq);
  for (int i = 0; i < m.nq; ++i) m.bias(i) = residual[i];
}

void MultibodyPlant::reset(double t_s, double distance_m, double speed_mps) {
  Model& m = *model_;
  t_ = t_s;
  y_.fill(0.0);
  // The tractor level on the road under its centre of mass, the trailer hanging on the fifth wheel,
  // every axle at its static place; the speed along the road.
  const double grade = road_.road().grade_rad(distance_m);
  const Vec2 t_dir{std::cos(grade), std::sin(grade)}, n_dir{-std::sin(grade), std::cos(grade)};
  const RoadPoint at = road_.point(distance_m);
  const Vec2 p0 = Vec2{at.x_m, at.y_m} + m.units[0].cg_height_m * n_dir;
  const auto place = [&](const Model::Unit& u, Vec2 p) {
    y_[static_cast<std::size_t>(u.q)] = grade;
    y_[static_cast<std::size_t>(u.q + 1)] = p.x;
    y_[static_cast<std::size_t>(u.q + 2)] = p.y;
    y_[static_cast<std::size_t>(m.nq + u.q + 1)] = speed_mps * t_dir.x;
    y_[static_cast<std::size_t>(m.nq + u.q + 2)] = speed_mps * t_dir.y;
  };
  place(m.units[0], p0);
  if (params_.trailer) {
    const double c = std::cos(grade), s = std::sin(grade);
    place(m.units[1], p0 + rotate(c, s, m.fifth_wheel) - rotate(c, s, m.kingpin));
  }
  for (Model::Axle& x : m.axles) x.road_s = distance_m + x.p.position_m;
  for (const Model::Group& g : m.groups) y_[static_cast<std::size_t>(g.omega)] = speed_mps / m.radius_m;
  if (m.lag >= 0) y_[static_cast<std::size_t>(m.lag)] = controls_.accelerator_pedal;
  at_rest_ = speed_mps <= 0.0;
  in_contact_ = false;
  mode_.gear = powertrain_.driveline().gearbox().engaged();
  mode_.clutch = select_clutch_state(y_.data(), mode_.gear);
  if (powertrain_.compliant(mode_)) y_[static_cast<std::size_t>(m.input)] = input_speed_radps(y_.data(), mode_);
  if (at_rest_) set_rest();
  refresh_inertia(y_.data());
}

double MultibodyPlant::input_speed_radps(const double* y, const PowertrainMode& mode) const {
  const Model& m = *model_;
  if (powertrain_.compliant(mode)) return y[m.input];
  if (mode.gear == 0) return 0.0;
  const Model::Group& driven = *std::find_if(m.groups.begin(), m.groups.end(), [](const Model::Group& g) { return g.driven; });
  return powertrain_.driveline().overall_ratio(mode.gear) * y[driven.omega];
}

ClutchState MultibodyPlant::select_clutch_state(const double* y, int gear) const {
  const bool stays = mode_.clutch == ClutchState::kLocked && mode_.gear == gear;
  const double input_locked = stays ? input_speed_radps(y, mode_) : 0.0;
  const double input_in_gear = gear > 0 && !stays ? input_speed_radps(y, PowertrainMode{gear, ClutchState::kOpen}) : 0.0;
  return powertrain_.select_clutch(mode_, gear, controls_, input_locked, input_in_gear);
}

MultibodyPlant::Evaluation MultibodyPlant::evaluate(const double* y, EnergyLedger* power) const {
  const Model& m = *model_;
  if (options_.exact_inertia) refresh_inertia(y);
  Evaluation e;
  const double r = m.radius_m;
  const std::size_t nq = static_cast<std::size_t>(m.nq);
  Coordinates tau = Coordinates::Zero(m.nq);
  const Vec2 down{0.0, -kGravity};

  // Kinematics of each unit's body: pose, and where a body-frame point is and how fast it moves.
  struct Pose {
    double c, s, w;
    Vec2 p, v;
  };
  std::array<Pose, kMaxUnits> poses{};
  for (std::size_t k = 0; k < m.units.size(); ++k) {
    const std::size_t q = static_cast<std::size_t>(m.units[k].q);
    poses[k] = {std::cos(y[q]), std::sin(y[q]), y[nq + q], {y[q + 1], y[q + 2]}, {y[nq + q + 1], y[nq + q + 2]}};
  }
  // A world force F at world point P on unit k's body (and on its axle's slider, if given).
  const auto apply = [&](std::size_t unit, Vec2 point, Vec2 force, int slider, Vec2 slider_axis) {
    const std::size_t q = static_cast<std::size_t>(m.units[unit].q);
    tau(static_cast<Eigen::Index>(q)) += cross(point - poses[unit].p, force);
    tau(static_cast<Eigen::Index>(q + 1)) += force.x;
    tau(static_cast<Eigen::Index>(q + 2)) += force.y;
    if (slider >= 0) tau(slider) += dot(force, slider_axis);
  };
  const auto torque = [&](std::size_t unit, double t) { tau(m.units[unit].q) += t; };
  double potential_rate = 0.0;
  for (std::size_t k = 0; k < m.units.size(); ++k) {
    apply(k, poses[k].p, m.units[k].sprung_kg * down, -1, {});
    potential_rate += m.units[k].sprung_kg * kGravity * poses[k].v.y;
  }

  // The road under the powered unit: speed, grade, distance.
  const Pose& body = poses[0];
  const RoadUnder below = road_.under(body.p.x, m.axles.front().road_s - params_.axles.front().position_m);
  e.distance = below.distance_m;
  e.grade_rad = below.grade_rad;
  const Vec2 tangent{below.cos_grade, below.sin_grade};
  e.speed = dot(body.v, tangent);

  // Each axle: its spring, its tyre's normal force, its speed along the road.
  const std::size_t n_axles = m.axles.size();
  std::array<double, kMaxAxles> normal{}, speed_t{}, contact_height{};
  std::array<Vec2, kMaxAxles> contact_t{}, contact_n{}, centre{}, axis{};
  double suspension_loss = 0.0;
  for (std::size_t i = 0; i < n_axles; ++i) {
    const Model::Axle& x = m.axles[i];
    const Pose& pose = poses[static_cast<std::size_t>(x.unit)];
    const double q = y[x.q], qd = y[nq + static_cast<std::size_t>(x.q)];
    const Vec2 local = rotate(pose.c, pose.s, {x.p.position_m, -x.depth_m + q});
    axis[i] = {-pose.s, pose.c};
    centre[i] = pose.p + local;
    const Vec2 velocity = pose.v + pose.w * perp(local) + qd * axis[i];
    // suspension: −(S_0 + k·q + c·q̇) on the slider
    tau(x.q) += -(x.preload_n + x.p.suspension_stiffness_n_per_m * q + x.p.suspension_damping_ns_per_m * qd);
    e.spring_energy_j += x.preload_n * q + 0.5 * x.p.suspension_stiffness_n_per_m * q * q;
    suspension_loss += x.p.suspension_damping_ns_per_m * qd * qd;
    apply(static_cast<std::size_t>(x.unit), centre[i], x.p.unsprung_mass_kg * down, x.q, axis[i]);
    potential_rate += x.p.unsprung_mass_kg * kGravity * velocity.y;
    // the road under the axle's centre, its normal and tangent
    const RoadUnder under = road_.under(centre[i].x, x.road_s);
    x.road_s = under.distance_m;
    contact_t[i] = {under.cos_grade, under.sin_grade};
    contact_n[i] = {-under.sin_grade, under.cos_grade};
    const double height = (centre[i].y - under.height_m) * under.cos_grade;
    contact_height[i] = height;
    const double deflection = x.free_radius_m - height, rate = -dot(velocity, contact_n[i]);
    if (deflection > 0.0) {
      normal[i] = std::max(0.0, x.p.tyre_stiffness_n_per_m * deflection + x.p.tyre_damping_ns_per_m * rate);
      e.spring_energy_j += 0.5 * x.p.tyre_stiffness_n_per_m * deflection * deflection;
      suspension_loss += (normal[i] - x.p.tyre_stiffness_n_per_m * deflection) * rate;
    }
    speed_t[i] = dot(velocity, contact_t[i]);
    e.axles[i].normal_load_n = normal[i];
    e.axles[i].suspension_travel_m = q;
  }

  // The powertrain on the driven group, and the brake blend.
  const Model::Group* driven = nullptr;
  for (const Model::Group& g : m.groups) driven = g.driven ? &g : driven;
  e.wheel_speed = y[driven->omega];
  e.input_speed = input_speed_radps(y, mode_);
  PowertrainInputs in;
  in.demand = m.lag >= 0 ? std::clamp(y[m.lag], 0.0, 1.0) : controls_.accelerator_pedal;
  in.input_speed_radps = e.input_speed;
  in.twist_rad = m.twist >= 0 ? y[m.twist] : 0.0;
  in.wheel_speed_radps = e.wheel_speed;
  in.speed_mps = e.speed;
  in.accessory_nm = accessory_nm_;
  in.brake_demand_n = controls_.brake_demand * params_.total_brake_force_n();
  const PowertrainForces f = powertrain_.evaluate(mode_, controls_, in, power);
  e.pm_speed = f.pm_speed;
  e.pm_torque = f.pm_torque;
  e.wheel_torque = f.wheel_torque;
  e.regen_n = f.regen_n;
  e.retarder_n = f.retarder_n;
  e.friction_n = f.friction_n;
  const double trailer_brake_share = params_.trailer ? params_.trailer->max_brake_force_n / params_.total_brake_force_n() : 0.0;

  // Each traction group: the tyres' (or track's) longitudinal forces, the torques on its wheels.
  const double grip = m.tracks ? std::get<TracksParams>(params_.running_gear).traction_coefficient
                               : std::get<WheelsParams>(params_.running_gear).tyre->peak_friction;
  double tyre_loss = 0.0, rolling_loss = 0.0, cornering_loss = 0.0, brake_loss = 0.0, hold_rolling = 0.0;
  const Road& road = road_.road();
  for (const Model::Group& g : m.groups) {
    const double omega = y[g.omega], kappa = y[g.kappa];
    double group_normal = 0.0, group_speed = 0.0;
    for (int a : g.axles) {
      group_normal += normal[static_cast<std::size_t>(a)];
      group_speed += speed_t[static_cast<std::size_t>(a)];
    }
    group_speed /= static_cast<double>(g.axles.size());
    double force_sum = 0.0, wheel_torque = 0.0;
    if (m.tracks) {
      const TracksParams& k = std::get<TracksParams>(params_.running_gear);
      const double track = k.traction_coefficient * group_normal * (1.0 - std::exp(-k.traction_slip_stiffness * std::abs(kappa) / k.traction_coefficient));
      force_sum = kappa >= 0.0 ? track : -track;
    }
    for (int a : g.axles) {
      const std::size_t i = static_cast<std::size_t>(a);
      const Model::Axle& x = m.axles[i];
      double fx = 0.0;
      if (at_rest_) {  // held: the contact tied where it stopped by the tyre's stiffness and a damper
        const double offset = x.road_s - m.anchors[i];
        fx = -x.hold_stiffness * offset - x.hold_damping * speed_t[i];
        brake_loss += x.hold_damping * speed_t[i] * speed_t[i];
        e.spring_energy_j += 0.5 * x.hold_stiffness * offset * offset;
      } else if (m.tracks) {
        fx = group_normal > 0.0 ? force_sum * normal[i] / group_normal : 0.0;
      } else {
        const Wheels& wheels = static_cast<const Wheels&>(*running_gear_);
        fx = x.tyre_scale * wheels.tyre_force_n(kappa, normal[i] / x.tyre_scale);
        force_sum += fx;
      }
      // rolling and cornering resistance against the motion, regularised at a standstill, on the
      // surface and curve under this axle (a trailer's tyres corner as the tractor's)
      const Surface& surface = road.surface(x.road_s);
      const double coeff = x.trailer ? (x.rolling_coeff + x.rolling_per_mps * std::abs(speed_t[i])) * surface.tyre_factor
                                     : running_gear_->resistance_coefficient(speed_t[i], surface);
      const double corner_coeff = running_gear_->cornering_coefficient(speed_t[i], road.curvature_per_m(x.road_s), surface);
      const double against = std::clamp(speed_t[i] / kRollingSpeed_mps, -1.0, 1.0);
      const double rolling = coeff * normal[i] * against, cornering = corner_coeff * normal[i] * against;
      hold_rolling += (coeff + corner_coeff) * normal[i];
      e.rolling_coeff_normal_n += coeff * normal[i];
      // The held contact's force acts where the tyre meets the road (the wheels do not turn to carry
      // its moment about the centre); a rolling tyre's at the centre, its moment in the wheel's spin.
      const Vec2 at = at_rest_ ? centre[i] - contact_height[i] * contact_n[i] : centre[i];
      apply(static_cast<std::size_t>(x.unit), at, fx * contact_t[i], x.q, axis[i]);
      apply(static_cast<std::size_t>(x.unit), centre[i], normal[i] * contact_n[i] - (rolling + cornering) * contact_t[i], x.q, axis[i]);
      rolling_loss += rolling * speed_t[i];
      cornering_loss += cornering * speed_t[i];
      tyre_loss += fx * (omega * r - speed_t[i]);
      e.axles[i].longitudinal_force_n = fx;
      e.axles[i].slip = kappa;
      // brakes on this axle (the sprockets' for the track), capped at what the tyre can take
      const double share = m.tracks ? 1.0 / static_cast<double>(g.axles.size())
                                    : x.p.brake_share * (x.trailer ? trailer_brake_share : 1.0 - trailer_brake_share);
      const double cap = grip * normal[i] * r;  // an ABS keeps the brake within the tyre's (or track's) grip
      const double brake = omega > 0.0 ? std::min(e.friction_n * share * r, cap) : 0.0;
      wheel_torque -= brake;
      brake_loss += brake * omega;
      torque(static_cast<std::size_t>(x.unit), brake);  // the caliper's reaction on the body
    }
    if (g.driven) {
      const double retarder = f.retarder_n * r;
      wheel_torque += f.wheel_torque - (omega > 0.0 ? retarder : 0.0);
      torque(0, -(f.wheel_torque - (omega > 0.0 ? retarder : 0.0)));  // the driveline's reaction on the body
    }
    double group_force = 0.0;
    for (int a : g.axles) group_force += e.axles[static_cast<std::size_t>(a)].longitudinal_force_n;
    const double inertia = g.inertia_kgm2 + (g.driven ? f.inertia_kgm2 : 0.0);
    e.ydot[static_cast<std::size_t>(g.omega)] = at_rest_ ? 0.0 : (wheel_torque - group_force * r) / inertia;
    e.ydot[static_cast<std::size_t>(g.kappa)] =
        at_rest_ ? 0.0 : (omega * r - group_speed - std::abs(group_speed) * kappa) / m.relaxation_m;
  }
  e.hold_n = e.friction_n + hold_rolling;

  // Air drag at the powered body's centre of mass, against its speed along the road.
  const double air_mps = e.speed + road_.road().headwind_mps(e.distance);  // the air's speed against the vehicle
  const double aero = 0.5 * params_.body.air_density_kgpm3 * params_.body.drag_area_m2 * air_mps * std::abs(air_mps);
  apply(0, body.p, -aero * tangent, -1, {});

  // The trailer on the fifth wheel: play and stiffness along the tractor's axis, the plate across it.
  double coupling_loss = 0.0;
  if (params_.trailer) {
    const TrailerParams& t = *params_.trailer;
    const Pose& p1 = poses[1];
    const Vec2 fw_local = rotate(body.c, body.s, m.fifth_wheel), kp_local = rotate(p1.c, p1.s, m.kingpin);
    const Vec2 fw = body.p + fw_local, kp = p1.p + kp_local;
    const Vec2 rel = kp - fw, rel_v = (p1.v + p1.w * perp(kp_local)) - (body.v + body.w * perp(fw_local));
    const Vec2 along{body.c, body.s}, across{-body.s, body.c};
    const double x = -dot(rel, along), xd = -dot(rel_v, along);  // the tractor ahead of the kingpin: positive
    const double gap = std::abs(x) - 0.5 * t.coupling_play_m;
    if (t.coupling_play_m == 0.0) {
      e.coupling_n = t.coupling_stiffness_n_per_m * x + t.coupling_damping_ns_per_m * xd;
    } else if (in_contact_ && gap > 0.0) {
      const double side = x >= 0.0 ? 1.0 : -1.0;
      e.coupling_n = side * std::max(0.0, t.coupling_stiffness_n_per_m * gap + t.coupling_damping_ns_per_m * xd * side);
    }
    const double spring_gap = t.coupling_play_m == 0.0 ? std::abs(x) : std::max(gap, 0.0);
    if (e.coupling_n != 0.0) coupling_loss += (e.coupling_n - (x >= 0.0 ? 1.0 : -1.0) * t.coupling_stiffness_n_per_m * spring_gap) * xd;
    if (e.coupling_n != 0.0 || t.coupling_play_m == 0.0) e.spring_energy_j += 0.5 * t.coupling_stiffness_n_per_m * spring_gap * spring_gap;
    const double h = dot(rel, across), hd = dot(rel_v, across);
    const double plate = m.kingpin_load_n - t.coupling_stiffness_n_per_m * h - t.coupling_damping_ns_per_m * hd;
    e.spring_energy_j += -m.kingpin_load_n * h + 0.5 * t.coupling_stiffness_n_per_m * h * h;
    coupling_loss += t.coupling_damping_ns_per_m * hd * hd;
    const Vec2 on_trailer = e.coupling_n * along + plate * across;
    apply(1, kp, on_trailer, -1, {});
    apply(0, fw, -1.0 * on_trailer, -1, {});
  }

  // u̇ = M⁻¹·(τ − C), q̇ = u.
  const Coordinates udot = m.inverse_mass * (tau - m.bias);
  for (std::size_t i = 0; i < nq; ++i) {
    e.ydot[i] = y[nq + i];
    e.ydot[nq + i] = udot(static_cast<Eigen::Index>(i));
  }
  const std::size_t q0 = static_cast<std::size_t>(m.units[0].q);
  const Vec2 accel{udot(static_cast<Eigen::Index>(q0 + 1)), udot(static_cast<Eigen::Index>(q0 + 2))};
  e.accel = dot(accel, tangent);
  // What an accelerometer on the body reads along its axis: (a − g)·x_body.
  e.specific_force = dot(accel - down, Vec2{body.c, body.s});
  e.grade_force_n = params_.total_mass_kg() * kGravity * std::sin(e.grade_rad);
  e.drive_n = f.wheel_torque / r;
  if (m.lag >= 0) e.ydot[static_cast<std::size_t>(m.lag)] = powertrain_.lag_rate(y[m.lag], controls_.accelerator_pedal);
  if (m.input >= 0) {
    const bool active = powertrain_.compliant(mode_);
    e.ydot[static_cast<std::size_t>(m.input)] = active ? f.input_accel : 0.0;
    e.ydot[static_cast<std::size_t>(m.twist)] = active ? f.twist_rate : 0.0;
  }
  if (power) {
    EnergyLedger& p = *power;
    p.tyre_slip_j = tyre_loss;
    p.rolling_j = rolling_loss;
    p.cornering_j = cornering_loss;
    p.aero_j = aero * e.speed;
    p.friction_brakes_j = brake_loss;
    p.retarder_j = f.retarder_n * r * (e.wheel_speed > 0.0 ? e.wheel_speed : 0.0);
    p.coupling_damping_j = coupling_loss;
    p.suspension_damping_j = suspension_loss;
    p.potential_j = potential_rate;
  }
  return e;
}

void MultibodyPlant::calc_derivatives(double /*t*/, const double* y, double* ydot) const {
  const Model& m = *model_;
  EnergyLedger power;
  const Evaluation e = evaluate(y, m.energy >= 0 ? &power : nullptr);
  const std::size_t n = m.energy >= 0 ? static_cast<std::size_t>(m.energy) : m.count;
  std::copy(e.ydot.begin(), e.ydot.begin() + static_cast<std::ptrdiff_t>(n), ydot);
  if (m.energy >= 0) {
    EnergyLedgerTerms rates = to_terms(power);
    rates.back() = 0.0;  // discrete_j changes only at events
    std::copy(rates.begin(), rates.end(), ydot + m.energy);
  }
}

void MultibodyPlant::calc_roots(double /*t*/, const double* y, double* g) const {
  const Model& m = *model_;
  const double input = input_speed_radps(y, mode_);
  // The speed along the road at the powered body (its tangent at the body's place).
  const std::size_t q0 = static_cast<std::size_t>(m.units[0].q), nq = static_cast<std::size_t>(m.nq);
  const RoadUnder below = road_.under(y[q0 + 1], m.axles.front().road_s - params_.axles.front().position_m);
  const double speed = y[nq + q0 + 1] * below.cos_grade + y[nq + q0 + 2] * below.sin_grade;
  g[kRootStandstill] = at_rest_ ? 1.0 : speed;
  g[kRootBreakaway] = at_rest_ ? hold_margin_n(y) : 1.0;
  g[kRootClutchLock] = powertrain_.clutch_lock_root(mode_, input);
  g[kRootEngineIdle] = powertrain_.engine_idle_root(mode_, controls_, input);
  g[kRootCouplingEnter] = g[kRootCouplingLeave] = 1.0;
  if (params_.trailer && params_.trailer->coupling_play_m > 0.0) {
    const double c0 = std::cos(y[q0]), s0 = std::sin(y[q0]);
    const std::size_t q1 = static_cast<std::size_t>(m.units[1].q);
    const double c1 = std::cos(y[q1]), s1 = std::sin(y[q1]);
    const Vec2 fw = Vec2{y[q0 + 1], y[q0 + 2]} + rotate(c0, s0, m.fifth_wheel);
    const Vec2 kp = Vec2{y[q1 + 1], y[q1 + 2]} + rotate(c1, s1, m.kingpin);
    const double gap = std::abs(dot(kp - fw, Vec2{c0, s0})) - 0.5 * params_.trailer->coupling_play_m;
    if (in_contact_) g[kRootCouplingLeave] = gap; else g[kRootCouplingEnter] = -gap;
  }
}

double MultibodyPlant::hold_margin_n(const double* y) const {
  const Evaluation e = evaluate(y, nullptr);
  return e.hold_n - (e.drive_n - e.grade_force_n);
}

double MultibodyPlant::step_limit_s() const {
  const Model& m = *model_;
  double rate = m.fixed_rate;
  const Model::Group* driven = nullptr;
  for (const Model::Group& g : m.groups) driven = g.driven ? &g : driven;
  if (powertrain_.compliant(mode_)) {
    const auto [k, c] = powertrain_.shaft_mode(mode_, driven->inertia_kgm2);
    rate = std::max(rate, mode_step_rate(k, c));
  }
  if (m.lag >= 0) rate = std::max(rate, 1.0 / powertrain_.driveline().prime_mover().torque_lag_s());
  const std::size_t q0 = static_cast<std::size_t>(m.units[0].q), nq = static_cast<std::size_t>(m.nq);
  const double speed = std::hypot(y_[nq + q0 + 1], y_[nq + q0 + 2]);
  rate = std::max(rate, speed / m.relaxation_m);
  return std::min(options_.max_step_s, kMaxStepPhase / rate);
}

double MultibodyPlant::kinetic_energy_j(const double* y, const PowertrainMode& mode) const {
  const Model& m = *model_;
  refresh_inertia(y);
  const Eigen::Map<const Eigen::VectorXd> u(y + m.nq, m.nq);
  double energy = 0.5 * u.dot(m.mass * u);
  for (const Model::Group& g : m.groups) energy += 0.5 * g.inertia_kgm2 * y[g.omega] * y[g.omega];
  const double input = input_speed_radps(y, mode);
  energy += powertrain_.kinetic_energy_j(mode, input, m.twist >= 0 ? y[m.twist] : 0.0);
  return energy + evaluate(y, nullptr).spring_energy_j;
}

double MultibodyPlant::kinetic_energy_j() const { return kinetic_energy_j(y_.data(), mode_); }

EnergyLedger MultibodyPlant::energy() const {
  return model_->energy < 0 ? EnergyLedger{} : from_terms(y_.data() + model_->energy);
}

void MultibodyPlant::book_discrete(double energy_before_j) {
  if (model_->energy >= 0) y_[static_cast<std::size_t>(model_->energy) + kEnergyLedgerTerms - 1] += kinetic_energy_j() - energy_before_j;
}

void MultibodyPlant::change_mode(const PowertrainMode& mode) {
  if (mode.gear == mode_.gear && mode.clutch == mode_.clutch) return;
  const Model& m = *model_;
  const double before = kinetic_energy_j();
  const bool was_compliant = powertrain_.compliant(mode_);
  mode_ = mode;
  if (m.input >= 0) {
    if (!powertrain_.compliant(mode_)) {
      y_[static_cast<std::size_t>(m.twist)] = 0.0;
    } else if (!was_compliant) {
      y_[static_cast<std::size_t>(m.input)] = input_speed_radps(y_.data(), PowertrainMode{mode_.gear, ClutchState::kOpen});
      y_[static_cast<std::size_t>(m.twist)] = 0.0;
    }
  }
  book_discrete(before);
}

void MultibodyPlant::set_rest() {
  Model& m = *model_;
  // Each contact held where its spring carries on with the force the tyre had (as it rolled).
  at_rest_ = false;
  const double before = kinetic_energy_j();
  const Evaluation e = evaluate(y_.data(), nullptr);
  for (std::size_t i = 0; i < m.axles.size(); ++i) {
    m.anchors[i] = m.axles[i].road_s + e.axles[i].longitudinal_force_n / m.axles[i].hold_stiffness;
  }
  for (const Model::Group& g : m.groups) {
    y_[static_cast<std::size_t>(g.omega)] = 0.0;
    y_[static_cast<std::size_t>(g.kappa)] = 0.0;
  }
  if (powertrain_.compliant(mode_)) {
    y_[static_cast<std::size_t>(m.input)] = 0.0;
    y_[static_cast<std::size_t>(m.twist)] = 0.0;
  }
  at_rest_ = true;
  book_discrete(before);
}

void MultibodyPlant::leave_rest() {
  // The tyres carry on with the force that held them: the slip that gives it.
  Model& m = *model_;
  const double before = kinetic_energy_j();
  const Evaluation e = evaluate(y_.data(), nullptr);
  for (const Model::Group& g : m.groups) {
    double force = 0.0;
    for (int a : g.axles) force += e.axles[static_cast<std::size_t>(a)].longitudinal_force_n;
    y_[static_cast<std::size_t>(g.kappa)] = force / g.stiffness_n;
  }
  at_rest_ = false;
  book_discrete(before);  // the held contacts' springs let go
}

void MultibodyPlant::advance(const Controls& controls, double t_end_s) {
  Model& m = *model_;
  Gearbox& gearbox = powertrain_.gearbox();
  controls_ = controls;
  gearbox.request(controls.gear_request, t_);
  while (t_ < t_end_s) {
    gearbox.update(t_);
    change_mode(PowertrainMode{gearbox.engaged(), select_clutch_state(y_.data(), gearbox.engaged())});
    const AccessoryLoad& accessories = powertrain_.driveline().accessories();
    accessory_nm_ = accessories.torque_nm(t_);
    double t_stop = std::min(t_end_s, accessories.next_change_s(t_));
    if (gearbox.shifting()) t_stop = std::min(t_stop, gearbox.shift_end_s());
    if (at_rest_ && hold_margin_n(y_.data()) < 0.0) leave_rest();
    if (t_stop - t_ <= kNegligibleSpan_s) {
      t_ = t_stop;
      continue;
    }
    // Simbody's inertia at the start of each span (every stage with exact_inertia: evaluate does it).
    if (!options_.exact_inertia) refresh_inertia(y_.data());
    const AdvanceOutcome outcome = integrator_.advance(t_, y_.data(), t_stop, step_limit_s());
    for (std::size_t i = 0; i < m.count; ++i) {
      if (!std::isfinite(y_[i])) throw RunFailure("multibody plant state is not finite at t = " + format_number(t_) + " s");
    }
    if (outcome.events == 0) continue;
    ++events_;
    if (fired(outcome, kRootStandstill)) set_rest();
    if (fired(outcome, kRootBreakaway)) leave_rest();
    if (fired(outcome, kRootClutchLock)) change_mode(PowertrainMode{mode_.gear, ClutchState::kLocked});
    if (fired(outcome, kRootEngineIdle)) {
      change_mode(PowertrainMode{mode_.gear, controls_.accelerator_pedal > 0.0 ? ClutchState::kSlipping : ClutchState::kOpen});
    }
    if (fired(outcome, kRootCouplingEnter)) in_contact_ = true;
    if (fired(outcome, kRootCouplingLeave)) in_contact_ = false;
  }
  t_ = t_end_s;
}

TruthSample MultibodyPlant::truth() const {
  // With the inertia of the span just integrated (the next span refreshes it).
  const Evaluation e = evaluate(y_.data(), nullptr);
  TruthSample s;
  s.t_s = t_;
  s.distance_m = e.distance;
  place_on_road(road_, e.distance, s);
  s.speed_mps = e.speed;
  s.accel_mps2 = e.accel;
  s.specific_force_mps2 = e.specific_force;
  s.wheel_speed_radps = e.wheel_speed;
  // A track has no wheel that rolls free: its speed over ground on the sprocket's radius, as the
  // longitudinal plant gives it.
  s.front_wheel_speed_radps = model_->tracks ? e.speed / model_->radius_m : y_[static_cast<std::size_t>(model_->groups.front().omega)];
  s.mass_kg = params_.total_mass_kg();
  s.grade_rad = e.grade_rad;
  s.rolling_resistance_coeff = e.rolling_coeff_normal_n / (s.mass_kg * kGravity * std::cos(e.grade_rad));
  powertrain_.report(mode_, controls_, e.pm_speed, e.pm_torque, accessory_nm_, s);
  s.shaft_torque_nm = e.wheel_torque;
  s.retarder_force_n = e.retarder_n;
  s.regen_force_n = e.regen_n;
  s.friction_brake_force_n = e.friction_n;
  s.coupling_force_n = e.coupling_n;
  return s;
}

void MultibodyPlant::change_payload(double /*delta_kg*/) {
  WB_CHECK(false, "the multibody plant cannot change its mass during a run");
}

WheelForceRange MultibodyPlant::wheel_force_range() const {
  const PowertrainMode in_gear = mode_.connected() ? mode_ : PowertrainMode{mode_.gear, ClutchState::kOpen};
  const double input = mode_.gear > 0 ? input_speed_radps(y_.data(), in_gear) : 0.0;
  const Model& m = *model_;
  const std::size_t q0 = static_cast<std::size_t>(m.units[0].q), nq = static_cast<std::size_t>(m.nq);
  const double speed = std::hypot(y_[nq + q0 + 1], y_[nq + q0 + 2]);
  const WheelTorqueRange t = powertrain_.wheel_torque_range(mode_, controls_, input, speed, accessory_nm_);
  return {t.pedal_up_nm / m.radius_m, t.pedal_off_nm / m.radius_m, t.pedal_down_nm / m.radius_m};
}

void MultibodyPlant::perturb_body(double heave_m, double pitch_rad) {
  const std::size_t q = static_cast<std::size_t>(model_->units[0].q);
  y_[q] += pitch_rad;
  y_[q + 2] += heave_m;
}

std::vector<AxleState> MultibodyPlant::axles() const {
  const Evaluation e = evaluate(y_.data(), nullptr);
  return {e.axles.begin(), e.axles.begin() + static_cast<std::ptrdiff_t>(model_->axles.size())};
}

double MultibodyPlant::pitch_rad() const { return y_[static_cast<std::size_t>(model_->units[0].q)]; }

double MultibodyPlant::body_height_m() const { return y_[static_cast<std::size_t>(model_->units[0].q + 2)]; }

}  // namespace wb
