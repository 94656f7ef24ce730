#include "estimators/estimator_registry.hpp"

#include <cmath>
#include <string>

#include "core/error.hpp"
#include "core/units.hpp"
#include "estimators/rls_mff.hpp"

namespace wb {
namespace {

std::vector<EstimatorInfo> build_catalog() {
  const RlsMffOptions d;  // the defaults, in SI
  EstimatorInfo rls_mff;
  rls_mff.type = "rls_mff";
  rls_mff.summary =
      "mass and grade by RLS with one forgetting factor per parameter, joint form with full covariance "
      "(multiple forgetting after Vahidi, Stefanopoulou & Peng 2005; [Shuttle 2024] §3.5)";
  rls_mff.options = {
      {"lambda_mass", d.lambda_mass, 0.9, 1.0, "forgetting factor of 1/m per 10 Hz update [-] ([Shuttle 2024] §3.7)"},
      {"lambda_grade", d.lambda_grade, 0.5, 1.0,
       "forgetting factor of C_r·cos θ + sin θ per 10 Hz update [-] ([Shuttle 2024] §3.7)"},
      {"initial_mass_kg", d.initial_mass_kg, 0.0, 1.0e6,
       "start mass [kg]; 0 = midway between nominal unladen and max mass (not the truth); projected onto "
       "[0.5·unladen, 2·max]"},
      {"initial_grade_deg", d.initial_grade_rad / kDegToRad, -25.0, 25.0, "start grade, positive uphill [deg]"},
      {"p0_inv_mass_per_n2", d.p0_inv_mass, 1e-16, 1e-2,
       "initial P of 1/m [1/N²]: prior variance of 1/m over the mass band / equation-error variance, "
       "(2.3e-5)²/0.07² for the 4x2 truck"},
      {"p0_grade_term_s4_per_m2", d.p0_grade_term, 1e-8, 1e2,
       "initial P of the grade term [s⁴/m²], about 100× its steady state (1 − lambda_grade)/g²"},
      {"p_min_inv_mass_per_n2", d.p_min_inv_mass, 0.0, 1e-2,
       "lower clamp of P of 1/m (keeps the gain alive; inactive by default) [1/N²]"},
      {"p_max_inv_mass_per_n2", d.p_max_inv_mass, 1e-16, 1e-2,
       "upper clamp of P of 1/m (against covariance wind-up; = the initial P) [1/N²]"},
      {"p_min_grade_term_s4_per_m2", d.p_min_grade_term, 0.0, 1e2, "lower clamp of P of the grade term [s⁴/m²]"},
      {"p_max_grade_term_s4_per_m2", d.p_max_grade_term, 1e-8, 1e2,
       "upper clamp of P of the grade term (against wind-up) [s⁴/m²]"},
      {"filter_cutoff_hz", d.regression.filter_cutoff_hz, 0.05, 4.0,
       "cut-off of the 2nd-order Butterworth pre-filters on acceleration and force [Hz], < 0.5/speed_period_s"},
      {"speed_period_s", d.regression.speed_period_s, 0.005, 1.0,
       "nominal wheel-speed frame period the pre-filters are designed for [s] (CCVS1: 0.1)"},
      {"min_speed_kmh", d.regression.min_speed_mps / kKmhToMps, 0.0, 200.0, "no update below this speed [km/h]"},
      {"shift_hold_s", d.regression.shift_hold_s, 0.0, 30.0, "no update this long after a gear change or clutch release [s]"},
      {"settle_s", d.regression.settle_s, 0.0, 60.0,
       "the gate conditions must hold this long before updates (pre-filters settle) [s]"},
      {"min_excitation_mps2", d.min_excitation_mps2, 0.0, 5.0,
       "an update counts as excited above this force variation per mass [m/s²]"},
      {"min_excited_updates", static_cast<double>(d.min_excited_updates), 0.0, 1.0e6,
       "excited updates before the estimate is valid [-] (integer)"},
  };
  return {rls_mff};
}

double option(const EstimatorInfo& info, const EstimatorOptionValues& values, const std::string& key) {
  for (const EstimatorOption& o : info.options) {
    if (o.key != key) continue;
    const auto it = values.find(key);
    return it == values.end() ? o.default_value : it->second;
  }
  WB_CHECK(false, "estimator '" + info.type + "' has no option '" + key + "'");
}

std::unique_ptr<Estimator> make_rls_mff(const std::string& name, const EstimatorInfo& info,
                                        const EstimatorOptionValues& v, const NominalVehicle& vehicle,
                                        const SignalSet& signals) {
  RlsMffOptions o;
  o.lambda_mass = option(info, v, "lambda_mass");
  o.lambda_grade = option(info, v, "lambda_grade");
  o.initial_mass_kg = option(info, v, "initial_mass_kg");
  o.initial_grade_rad = option(info, v, "initial_grade_deg") * kDegToRad;
  o.p0_inv_mass = option(info, v, "p0_inv_mass_per_n2");
  o.p0_grade_term = option(info, v, "p0_grade_term_s4_per_m2");
  o.p_min_inv_mass = option(info, v, "p_min_inv_mass_per_n2");
  o.p_max_inv_mass = option(info, v, "p_max_inv_mass_per_n2");
  o.p_min_grade_term = option(info, v, "p_min_grade_term_s4_per_m2");
  o.p_max_grade_term = option(info, v, "p_max_grade_term_s4_per_m2");
  o.regression.filter_cutoff_hz = option(info, v, "filter_cutoff_hz");
  o.regression.speed_period_s = option(info, v, "speed_period_s");
  o.regression.min_speed_mps = option(info, v, "min_speed_kmh") * kKmhToMps;
  o.regression.shift_hold_s = option(info, v, "shift_hold_s");
  o.regression.settle_s = option(info, v, "settle_s");
  o.min_excitation_mps2 = option(info, v, "min_excitation_mps2");
  const double n = option(info, v, "min_excited_updates");
  require_input(n == std::floor(n), "rls_mff: min_excited_updates = " + std::to_string(n) + " must be an integer");
  o.min_excited_updates = static_cast<std::uint32_t>(n);
  return std::make_unique<RlsMff>(name, vehicle, signals, o);
}

}  // namespace

const std::vector<EstimatorInfo>& estimator_catalog() {
  static const std::vector<EstimatorInfo> catalog = build_catalog();
  return catalog;
}

const EstimatorInfo* find_estimator(const std::string& type) {
  for (const EstimatorInfo& info : estimator_catalog()) {
    if (info.type == type) return &info;
  }
  return nullptr;
}

std::unique_ptr<Estimator> make_estimator(const std::string& type, const std::string& name,
                                          const EstimatorOptionValues& options, const NominalVehicle& vehicle,
                                          const SignalSet& signals) {
  const EstimatorInfo* info = find_estimator(type);
  WB_CHECK(info != nullptr, "unknown estimator type '" + type + "'");
  for (const auto& [key, value] : options) {
    const EstimatorOption* found = nullptr;
    for (const EstimatorOption& o : info->options) {
      if (o.key == key) found = &o;
    }
    WB_CHECK(found != nullptr, "estimator '" + type + "' has no option '" + key + "'");
    WB_CHECK(value >= found->min && value <= found->max,
             "estimator '" + type + "': option '" + key + "' = " + std::to_string(value) + " is outside [" +
                 std::to_string(found->min) + ", " + std::to_string(found->max) + "]");
  }
  if (type == "rls_mff") return make_rls_mff(name, *info, options, vehicle, signals);
  WB_CHECK(false, "estimator type '" + type + "' is in the catalog but has no factory");
}

}  // namespace wb
