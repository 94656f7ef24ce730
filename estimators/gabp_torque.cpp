#include "estimators/gabp_torque.hpp"

#include <cmath>
#include <memory>
#include <utility>

#include "core/error.hpp"
#include "core/units.hpp"
#include "estimators/estimator_registry.hpp"

namespace wb {
namespace {

// Longest rls_f holds a sample back (its container's t_s plus a GNSS chord's wait, 60 s) with a margin [s].
constexpr double kFeatureMemoryS = 200.0;


std::vector<ParameterSpec> gabp_torque_parameters() {
  const GabpTorqueOptions d;
  using P = ParameterSpec;
  return {
      P::number("lambda", d.screening.lambda, 0.9, 1.0, "RLS forgetting factor per 10 Hz update [-] ([Jia 2023] §2: 0.98)"),
      P::number("label_coeff", d.label_coeff, 0.0, 0.3,
                "f taken as known in the training labels (eq. 1) [-]; 0 = the nominal vehicle's"),
      P::integer("training_samples", d.training_samples, 10, 100000, "screened 10 Hz samples in the training set [-]"),
      P::integer("hidden", d.hidden, 1, 100, "hidden neurons [-] ([Jia 2023] §4: 10)"),
      P::integer("epochs", d.training.epochs, 0, 100000, "most BP epochs [-]"),
      P::number("learning_rate", d.training.learning_rate, 1e-6, 10.0, "initial BP learning rate [-] (not in the seed)"),
      P::integer("ga_generations", d.ga.generations, 0, 10000, "GA generations [-] ([Jia 2023] §4: 30)"),
      P::integer("ga_population", d.ga.population, 2, 10000, "GA population [-] ([Jia 2023] §4: 5)"),
      P::number("ga_crossover", d.ga.crossover, 0.0, 1.0, "GA crossover probability [-] ([Jia 2023] §4: 0.7)"),
      P::number("ga_mutation", d.ga.mutation, 0.0, 1.0, "GA mutation probability per gene [-] ([Jia 2023] §4: 0.1)"),
      P::number("ga_gene_bound", d.ga.gene_bound, 0.01, 100.0, "GA genes within [-bound, bound] [-]"),
      P::integer("seed", static_cast<long long>(d.seed), 0, 1000000000, "seed of the GA's random stream [-]"),
      P::number("settle_s", d.screening.settle_s, 0.0, 120.0, "rls_f's t_s [s] ([Jia 2023] §3: 10)"),
      P::number("max_accel_mps2", d.screening.max_accel_mps2, 0.01, 5.0, "rls_f's a_th [m/s²] ([Jia 2023] §3: 0.4)"),
      P::number("heading_chord_m", d.screening.heading_chord_m, 1.0, 1000.0, "rls_f's GNSS chord [m]"),
      P::integer("min_updates", d.screening.min_updates, 0, 1000000, "RLS updates after training before f is valid [-]"),
  };
}

std::unique_ptr<Estimator> make_gabp_torque(const EstimatorContext& c) {
  const EstimatorParameters& p = c.parameters;
  GabpTorqueOptions o;
  o.screening.lambda = p.number("lambda");
  o.label_coeff = p.number("label_coeff");
  o.training_samples = static_cast<std::uint32_t>(p.integer("training_samples"));
  o.hidden = static_cast<int>(p.integer("hidden"));
  o.training.epochs = static_cast<int>(p.integer("epochs"));
  o.training.learning_rate = p.number("learning_rate");
  o.ga.generations = static_cast<int>(p.integer("ga_generations"));
  o.ga.population = static_cast<int>(p.integer("ga_population"));
  o.ga.crossover = p.number("ga_crossover");
  o.ga.mutation = p.number("ga_mutation");
  o.ga.gene_bound = p.number("ga_gene_bound");
  o.seed = static_cast<std::uint64_t>(p.integer("seed"));
  o.screening.settle_s = p.number("settle_s");
  o.screening.max_accel_mps2 = p.number("max_accel_mps2");
  o.screening.heading_chord_m = p.number("heading_chord_m");
  o.screening.min_updates = static_cast<std::uint32_t>(p.integer("min_updates"));
  return std::make_unique<GabpTorque>(c.name, c.vehicle, c.signals, o);
}

const EstimatorRegistration kRegistration{EstimatorInfo{
    "gabp_torque",
    "rolling-resistance coefficient by RLS on the engine torque of a 4-10-1 network (GA-initialised, then BP) "
    "trained on screened driving with eq. 1's labels (Jia et al. 2023, Sensors 23:7549)",
    {{bus_signal::kWheelSpeed},
     {bus_signal::kActualEngineTorque},
     {bus_signal::kCurrentGear},
     {bus_signal::kEngineSpeed},
     {bus_signal::kAcceleratorPedal}},
    gabp_torque_parameters(),
    make_gabp_torque}};

MultiForgettingRls<1>::Options rls_options(const RlsFOptions& o) {
  MultiForgettingRls<1>::Options r;
  r.lambda(0) = o.lambda;
  r.p0(0) = o.p0;
  r.theta_min(0) = 0.0;
  r.theta_max(0) = o.max_coeff;
  return r;
}

}  // namespace

void GabpTorqueOptions::validate() const {
  screening.validate();
  require_input(std::isfinite(label_coeff) && label_coeff >= 0.0 && label_coeff <= screening.max_coeff,
                "gabp_torque: label_coeff = " + std::to_string(label_coeff) + " is outside [0, max_coeff]");
  require_input(training_samples >= 10, "gabp_torque: training_samples must be at least 10");
  require_input(hidden >= 1, "gabp_torque: hidden must be at least 1");
  training.validate();
  ga.validate();
}

GabpTorque::GabpTorque(std::string name, const NominalVehicle& vehicle, const SignalSet& signals,
                       const GabpTorqueOptions& options)
    : name_(std::move(name)),
      options_((options.validate(), options)),
      vehicle_(vehicle),
      weight_n_(0.0),
      speed_(signals.require(bus_signal::kWheelSpeed)),
      engine_speed_(signals.require(bus_signal::kEngineSpeed)),
      pedal_(signals.require(bus_signal::kAcceleratorPedal)),
      screening_(name_, vehicle, signals, options.screening),
      network_(4, options.hidden, Mlp::Activation::kTanh, Mlp::Scaling::kMinMax),
      rls_(rls_options(screening_.options()), Rls::Vector::Constant(screening_.options().initial_coeff)) {
  if (options_.label_coeff == 0.0) options_.label_coeff = screening_.options().initial_coeff;
  weight_n_ = screening_.options().mass_kg * kGravity;
  screening_.set_sample_observer([this](const RlsFSample& s) { on_sample(s); });
  estimate_.rolling_resistance_coeff.value = rls_.theta()(0);
}

void GabpTorque::update(double t_s, const SignalSnapshot& signals) {
  read_features(t_s, signals);
  screening_.update(t_s, signals);
}

void GabpTorque::read_features(double t_s, const SignalSnapshot& signals) {
  const SignalValue& engine = signals.get(engine_speed_);
  if (engine.count != n_engine_) {
    n_engine_ = engine.count;
    engine_sum_ += engine.value;  // a NaN makes the interval's mean NaN: no features for it
    ++engine_frames_;
  }
  const SignalValue& pedal = signals.get(pedal_);
  if (pedal.count != n_pedal_) {
    n_pedal_ = pedal.count;
    pedal_sum_ += pedal.value;
    ++pedal_frames_;
  }
  const SignalValue& speed = signals.get(speed_);
  if (speed.count == n_speed_) return;
  n_speed_ = speed.count;
  const double engine_mean = engine_frames_ > 0 ? engine_sum_ / engine_frames_ : std::nan("");
  const double pedal_mean = pedal_frames_ > 0 ? pedal_sum_ / pedal_frames_ : std::nan("");
  engine_sum_ = pedal_sum_ = 0.0;
  engine_frames_ = pedal_frames_ = 0;
  const double dt = t_s - previous_t_s_;
  if (have_previous_ && dt > 0.0 && std::isfinite(engine_mean) && std::isfinite(pedal_mean)) {
    Features f{t_s, {}};
    f.x << engine_mean, (engine_mean - previous_engine_) / dt, pedal_mean, (pedal_mean - previous_pedal_) / dt;
    features_.push_back(f);
  }
  have_previous_ = std::isfinite(engine_mean) && std::isfinite(pedal_mean);
  previous_t_s_ = t_s;
  previous_engine_ = engine_mean;
  previous_pedal_ = pedal_mean;
  while (!features_.empty() && t_s - features_.front().t_s > kFeatureMemoryS) features_.pop_front();
}

double GabpTorque::force_per_nm(int gear, double torque_nm) const {
  const double i = vehicle_.overall_ratio(gear);
  const double eta = vehicle_.driveline_efficiency(gear);
  return torque_nm >= 0.0 ? i * eta / vehicle_.wheel_radius_m : i / (eta * vehicle_.wheel_radius_m);
}

void GabpTorque::on_sample(const RlsFSample& s) {
  const Features* f = nullptr;
  for (auto it = features_.rbegin(); it != features_.rend(); ++it) {
    if (it->t_s == s.t_s) {  // the same frame's time, the same double
      f = &*it;
      break;
    }
    if (it->t_s < s.t_s) break;
  }
  if (f == nullptr) return;  // no engine speed or pedal for that interval
  if (!diagnostics_.trained) {
    // eq. 1 with the known coefficient, solved for the torque (tractive force ≥ 0: no 1/η branch).
    const double force = weight_n_ * options_.label_coeff * s.h + s.resistance_n;
    training_x_.push_back(f->x);
    training_y_.push_back(force / force_per_nm(s.gear, force));
    diagnostics_.training_set = training_x_.size();
    if (training_x_.size() >= options_.training_samples) train();
    return;
  }
  const double torque = network_.predict(f->x);
  if (!std::isfinite(torque)) return;
  const double y = (torque * force_per_nm(s.gear, torque) - s.resistance_n) / weight_n_;
  Rls::Vector h;
  h(0) = s.h;
  if (std::isnan(rls_.update(h, y).error)) return;
  ++diagnostics_.updates;
  diagnostics_.last_torque_nm = torque;
  diagnostics_.last_bus_torque_nm = s.torque_nm;
  estimate_.rolling_resistance_coeff.value = rls_.theta()(0);
  estimate_.rolling_resistance_coeff.valid = diagnostics_.updates >= screening_.options().min_updates;
}

void GabpTorque::train() {
  const auto n = static_cast<Eigen::Index>(training_x_.size());
  Eigen::MatrixXd x(n, 4);
  Eigen::VectorXd y(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    x.row(k) = training_x_[static_cast<std::size_t>(k)].transpose();
    y(k) = training_y_[static_cast<std::size_t>(k)];
  }
  network_.fit_scaling(x, y);
  diagnostics_.ga_error = initialise_mlp_by_ga(network_, x, y, options_.ga, options_.seed);
  const MlpBackpropResult r = train_mlp_by_backprop(network_, x, y, options_.training);
  diagnostics_.bp_error = r.final_error;
  diagnostics_.bp_epochs = r.epochs;
  double sse = 0.0, sst = 0.0;
  const double mean = y.mean();
  for (Eigen::Index k = 0; k < n; ++k) {
    const double e = network_.predict(x.row(k).transpose()) - y(k);
    sse += e * e;
    sst += (y(k) - mean) * (y(k) - mean);
  }
  diagnostics_.training_rmse_nm = std::sqrt(sse / static_cast<double>(n));
  diagnostics_.training_r2 = sst > 0.0 ? 1.0 - sse / sst : std::nan("");
  diagnostics_.trained = true;
  training_x_.clear();
  training_x_.shrink_to_fit();
  training_y_.clear();
  training_y_.shrink_to_fit();
}

}  // namespace wb
