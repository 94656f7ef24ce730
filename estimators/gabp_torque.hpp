#pragma once
/// @file
/// gabp_torque: the whole method of [Jia 2023]: the engine torque predicted by a 4–10–1 GA–BP
/// network from the engine speed and the accelerator pedal, and the rolling-resistance coefficient
/// f by RLS (λ = 0.98) on eq. 3 with that torque, on rls_f's screened stretches.
///
/// @system GabpTorque
///   inputs   the decoded bus: engine_speed n_e [rad/s] (EEC1), accelerator_pedal β [0, 1] (EEC2),
///            and what rls_f reads (its screening, its acceleration filter, its regression terms)
///   outputs  Estimate::rolling_resistance_coeff f̂ [-] (valid once the network is trained and the
///            RLS has made min_updates updates); mass and grade NaN, not valid
///   state    an RlsF (screening and the terms of eq. 3), the network (an Mlp: tanh, min-max), its training set,
///            f̂ and its normalised covariance (MultiForgettingRls<1>)
///   parameters  GabpTorqueOptions; NominalVehicle (as rls_f)
///
/// Features per CCVS1 interval k (the seed's T_e = f(n_e, n'_e, β, β'), §4): n̄_e and β̄ the means of
/// the EEC1 and EEC2 frames of the interval, n'_e = (n̄_e,k − n̄_e,k−1)/Δt, β' likewise (backward
/// differences: the seed does not say how it differentiates; the extraction's default).
/// Training labels ([Jia 2023] §4, "after obtaining â … F_t was calculated according to Formula (1),
/// and the T_e was further obtained"): T_label = (m·g·f_label·cos α + R_k)·r/(i_g·η_g), R_k =
/// ½ρC_dA·v̄² + m·g·sin α + (m + m_rot)·â — eq. 1 with a coefficient f_label the paper must have
/// taken as known (the road's measured f; the extraction, §3.3 and §6.2.1). The first
/// training_samples screened samples are the training set; the network is then trained once
/// (GA then BP, seeded, see mlp_trainers.hpp) and every later sample's torque is the network's T̂_e:
///   y_k = (T̂_e·i_g·η_g/r − R_k)/(m·g),  h_k = cos α,  RLS with λ as rls_f.
/// So on the road it was trained on, f̂ returns f_label whatever the road's real f (the paper's
/// circular validation): the tests show it.

#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "estimators/estimator.hpp"
#include "estimators/mlp.hpp"
#include "estimators/mlp_trainers.hpp"
#include "estimators/multi_forgetting_rls.hpp"
#include "estimators/rls_f.hpp"

namespace wb {

/// Options of gabp_torque, SI.
struct GabpTorqueOptions {
  RlsFOptions screening;             ///< rls_f's screening, filter and regression settings (its lambda is gabp's too)
  double label_coeff = 0.0;          ///< f_label of the training labels [-]; 0: the nominal vehicle's
  std::uint32_t training_samples = 1000;  ///< screened samples in the training set (100 s at 10 Hz) [-]
  int hidden = 10;                   ///< hidden neurons ([Jia 2023] §4: 10)
  MlpBackpropOptions training;        ///< BP settings ([Jia 2023] eq. 18)
  MlpGaOptions ga;                 ///< GA settings ([Jia 2023] §4)
  std::uint64_t seed = 1;            ///< seed of the GA's stream
  /// Throws InputError naming the first invalid option.
  void validate() const;
};

/// What gabp_torque has done so far.
struct GabpTorqueDiagnostics {
  std::uint64_t training_set = 0;     ///< samples collected for training
  bool trained = false;               ///< the network is trained
  double ga_error = 0.0;              ///< training error E of the GA's best chromosome [-]
  double bp_error = 0.0;              ///< training error E after BP [-]
  int bp_epochs = 0;                  ///< BP epochs run
  double training_rmse_nm = 0.0;      ///< RMS of T̂_e − T_label over the training set [N·m] (the seed's σ_e)
  double training_r2 = 0.0;           ///< 1 − Σ(T_label − T̂_e)²/Σ(T_label − T̄_label)² ([Jia 2023] eq. 20's R)
  std::uint64_t updates = 0;          ///< RLS updates with the network's torque
  double last_torque_nm = 0.0;        ///< T̂_e of the last update [N·m]
  double last_bus_torque_nm = 0.0;    ///< the bus's net torque at the last update [N·m]
};

/// f by RLS on the GA–BP network's engine torque (see file comment).
class GabpTorque final : public Estimator {
 public:
  /// An estimator called `name` for `vehicle` reading a bus that carries `signals` (InputError
  /// without what rls_f needs, the engine speed or the accelerator pedal), with `options` (validated).
  GabpTorque(std::string name, const NominalVehicle& vehicle, const SignalSet& signals, const GabpTorqueOptions& options);
  GabpTorque(const GabpTorque&) = delete;
  GabpTorque& operator=(const GabpTorque&) = delete;

  /// Reads the bus at t_s (features, then rls_f's screening, which hands over its samples).
  void update(double t_s, const SignalSnapshot& signals) override;
  /// Current f̂ (mass and grade NaN, not valid).
  Estimate estimate() const override { return estimate_; }
  /// Instance name.
  const std::string& name() const override { return name_; }
  /// Counters, the training's figures, the last update's torques.
  const GabpTorqueDiagnostics& diagnostics() const { return diagnostics_; }
  /// The screening estimator inside (its own f̂ is from the bus's torque).
  const RlsF& screening() const { return screening_; }
  /// The network (zero weights until trained).
  const Mlp& network() const { return network_; }

 private:
  using Rls = MultiForgettingRls<1>;
  struct Features {
    double t_s;
    Eigen::Vector4d x;  // n̄_e [rad/s], n'_e [rad/s²], β̄ [-], β' [1/s]
  };
  void read_features(double t_s, const SignalSnapshot& signals);
  void on_sample(const RlsFSample& s);
  void train();
  double force_per_nm(int gear, double torque_nm) const;

  std::string name_;
  GabpTorqueOptions options_;
  NominalVehicle vehicle_;
  double weight_n_;
  std::size_t speed_, engine_speed_, pedal_;
  std::uint64_t n_speed_ = 0, n_engine_ = 0, n_pedal_ = 0;
  double engine_sum_ = 0.0, pedal_sum_ = 0.0;
  int engine_frames_ = 0, pedal_frames_ = 0;
  bool have_previous_ = false;
  double previous_t_s_ = 0.0, previous_engine_ = 0.0, previous_pedal_ = 0.0;
  std::deque<Features> features_;  // per wheel-speed frame, as long as rls_f may hold a sample back
  std::vector<Eigen::Vector4d> training_x_;
  std::vector<double> training_y_;
  RlsF screening_;
  Mlp network_;
  Rls rls_;
  Estimate estimate_;
  GabpTorqueDiagnostics diagnostics_;
};

}  // namespace wb
