#pragma once
/// @file
/// mlp: [RTME 2023]'s step 2, trip mass from a multilayer perceptron (estimators/mlp.hpp, an Mlp
/// with ReLU units and standardised scaling, trained by Adam: estimators/mlp_trainers.hpp) of the
/// paper's five inputs (§2.4.2): engine speed E [rpm], wheel-based speed W [km/h], engine % torque
/// Q [%], the vehicle model M (as its GVW [kg]) and altitude grade D [%], each the mean over the
/// trip's filtered samples. The samples are telematics_zscore's (the filters of Tables 4 and 5 on
/// the 1 Hz rows, estimators/telematics_zscore.hpp), so the MLP sees the data the paper's did.
///
/// @system MlpMass
///   inputs   the decoded bus, as telematics_zscore reads it
///   outputs  Estimate: mass [kg], valid
///   state    a TelematicsZscore (rows, gates, trip), the Mlp
///   parameters  weights_file (see mlp.hpp: inputs engine_speed_rpm wheel_speed_kmh torque_pct gvw_kg
///            grade_pct, target log_mass_kg, as `weighbridge train` writes it), min_samples, trip_break_s
///   m = exp(MLP(x̄_trip))   (the output is ln m: the paper trains on a logarithmic loss)
///
/// Valid once the trip has min_samples samples (the paper's 5) and while the prediction is finite
/// and positive; it is re-predicted at every new sample, held otherwise, and not valid after a
/// trip break until the new trip has min_samples.

#include <string>
#include <vector>

#include "estimators/estimator.hpp"
#include "estimators/mlp.hpp"
#include "estimators/telematics_zscore.hpp"

namespace wb {

/// The input names a weights file for `mlp` must give, in this order.
const std::vector<std::string>& mlp_mass_input_names();
/// The target name a weights file for `mlp` must give.
inline const char* const kMlpMassTarget = "log_mass_kg";
/// The inputs of `f` in the order of mlp_mass_input_names().
Eigen::VectorXd mlp_mass_inputs(const TripFeatures& f);
/// Throws InputError (naming `file`) unless `mlp` fits the `mlp` estimator: its inputs and target.
void check_mlp_mass_weights(const Mlp& mlp, const std::string& file);

/// Trip mass by an MLP of the trip's mean inputs (see file comment).
class MlpMass final : public Estimator {
 public:
  /// An estimator called `name` predicting with `mlp` (checked), the trip's samples gated by
  /// `gates` (validated), for `vehicle` on a bus that carries `signals`.
  MlpMass(std::string name, const NominalVehicle& vehicle, const SignalSet& signals, const TelematicsZscoreOptions& gates,
          Mlp mlp);
  /// Reads the bus at t_s.
  void update(double t_s, const SignalSnapshot& signals) override;
  /// Current mass.
  Estimate estimate() const override { return estimate_; }
  /// Instance name.
  const std::string& name() const override { return name_; }
  /// The gating estimator (its trip and diagnostics).
  const TelematicsZscore& samples() const { return samples_; }

 private:
  std::string name_;
  TelematicsZscore samples_;
  Mlp mlp_;
  std::size_t seen_samples_ = 0;
  std::uint64_t seen_trips_ = 1;
  int min_samples_;
  Estimate estimate_;
};

}  // namespace wb
