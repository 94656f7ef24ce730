// flat_road_mass: an estimator written outside weighbridge. It registers itself as the shipped
// ones do, and reuses the installed building block LongitudinalRegression (filtered force and
// acceleration, gated on speed, brake, clutch and shifts).
//
// Model (a flat road assumed): F − m_rot·a = m·(a + g·C_r), so with φ = a + g·C_r and
// y = F − m_rot·a, least squares with forgetting λ per update: m̂ = Σλ^(k−i)·φ_i·y_i / Σλ^(k−i)·φ_i².
// On a grade it is biased by m·g·sin θ/φ; that is what the example shows against rls_mff.

#include <memory>
#include <string>

#include "core/units.hpp"
#include "estimators/estimator_registry.hpp"
#include "estimators/longitudinal_regression.hpp"

namespace {

class FlatRoadMass final : public wb::Estimator {
 public:
  explicit FlatRoadMass(const wb::EstimatorContext& c)
      : name_(c.name),
        lambda_(c.parameters.number("lambda")),
        min_excitation_mps2_(c.parameters.number("min_accel_mps2")),
        rolling_resistance_(c.vehicle.rolling_resistance_coeff),
        regression_(c.vehicle, c.signals, wb::LongitudinalRegression::Options{}) {}

  void update(double t_s, const wb::SignalSnapshot& signals) override {
    if (!regression_.update(t_s, signals)) return;
    const wb::RegressionSample& s = regression_.sample();
    if (!s.accept || std::abs(s.accel_mps2) < min_excitation_mps2_) return;  // too little excitation
    const double phi = s.accel_mps2 + wb::kGravity * rolling_resistance_;
    const double y = s.force_n - s.reflected_mass_kg * s.accel_mps2;
    phi_y_ = lambda_ * phi_y_ + phi * y;
    phi_phi_ = lambda_ * phi_phi_ + phi * phi;
    ++updates_;
    estimate_.mass_kg.value = phi_y_ / phi_phi_;
    estimate_.mass_kg.valid = updates_ >= 50;
  }
  wb::Estimate estimate() const override { return estimate_; }
  const std::string& name() const override { return name_; }

 private:
  std::string name_;
  double lambda_;
  double min_excitation_mps2_;
  double rolling_resistance_;
  wb::LongitudinalRegression regression_;
  double phi_y_ = 0.0, phi_phi_ = 0.0;
  long updates_ = 0;
  wb::Estimate estimate_;
};

const wb::EstimatorRegistration kRegistration{wb::EstimatorInfo{
    "flat_road_mass",
    "mass by least squares on F = m·(a + g·C_r), a flat road assumed (an example from outside the project)",
    {{wb::bus_signal::kWheelSpeed}, {wb::bus_signal::kActualEngineTorque, wb::bus_signal::kMotorTorque}},
    {wb::ParameterSpec::number("lambda", 0.999, 0.9, 1.0, "forgetting factor per accepted update [-]"),
     wb::ParameterSpec::number("min_accel_mps2", 0.2, 0.0, 5.0, "updates only where |a| is at least this [m/s²]")},
    [](const wb::EstimatorContext& c) { return std::make_unique<FlatRoadMass>(c); }}};

}  // namespace
