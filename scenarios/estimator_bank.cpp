#include "scenarios/estimator_bank.hpp"

#include <fmt/format.h>

#include <cmath>
#include <iterator>

#include "estimators/estimator_registry.hpp"

namespace wb {
namespace {

// A fixed-point number, or NaN spelled as MATLAB, pandas and numpy read it.
std::string fixed_or_nan(double value, int decimals) {
  return std::isfinite(value) ? fmt::format("{:.{}f}", value, decimals) : "NaN";
}

// sqrt of a variance, NaN where there is none.
double sd(const EstimatedQuantity& q) { return std::sqrt(q.variance); }

void write_estimate_row(std::ostream& out, double t_s, const std::string& name, const Estimate& e) {
  fmt::memory_buffer b;
  fmt::format_to(std::back_inserter(b), "{:.3f},{},{},{},{},{},{},{},{},{},{}\n", t_s, name, fixed_or_nan(e.mass_kg.value, 2),
                 fixed_or_nan(e.grade_rad.value, 7), fixed_or_nan(e.rolling_resistance_coeff.value, 6),
                 e.mass_kg.valid ? 1 : 0, e.grade_rad.valid ? 1 : 0, e.rolling_resistance_coeff.valid ? 1 : 0,
                 fixed_or_nan(sd(e.mass_kg), 2), fixed_or_nan(sd(e.grade_rad), 7),
                 fixed_or_nan(sd(e.rolling_resistance_coeff), 6));
  out.write(b.data(), static_cast<std::streamsize>(b.size()));
}

}  // namespace

std::string estimates_csv_header() {
  return "t_s,estimator,mass_kg,grade_rad,rolling_resistance_coeff,mass_valid,grade_valid,rolling_resistance_valid,"
         "mass_sd_kg,grade_sd_rad,rolling_resistance_sd\n";
}

EstimatorBank::EstimatorBank(const MessageCatalog& catalog, const DecoderOptions& decoder,
                             const std::vector<EstimatorSpec>& specs, const NominalVehicle& nominal,
                             const MetricsOptions& metrics)
    : decoder_(catalog, decoder), snapshot_(catalog.signals().size()) {
  for (const EstimatorSpec& e : specs) {
    estimators_.push_back(make_estimator(e.type, e.name, e.parameters, nominal, catalog.signals()));
    accumulators_.emplace_back(metrics);
    names_.push_back(e.name);
  }
}

void EstimatorBank::on_frame(const CanFrame& frame, const EstimatorObserver& observer) {
  decoder_.decode(frame, snapshot_);
  // Every frame reaches the estimators before the next can overwrite it, whatever the tick.
  for (std::size_t i = 0; i < estimators_.size(); ++i) {
    estimators_[i]->update(frame.t_s, snapshot_);
    if (observer) observer(i, *estimators_[i], snapshot_);
  }
}

void EstimatorBank::on_tick(double t_end, const TruthSample& truth, std::ostream* estimates_csv) {
  for (std::size_t i = 0; i < estimators_.size(); ++i) {
    const Estimate e = estimators_[i]->estimate();
    accumulators_[i].add(truth, e);
    if (estimates_csv) write_estimate_row(*estimates_csv, t_end, names_[i], e);
  }
}

std::vector<EstimatorMetrics> EstimatorBank::metrics() const {
  std::vector<EstimatorMetrics> out;
  for (const MetricsAccumulator& a : accumulators_) out.push_back(a.result());
  return out;
}

}  // namespace wb
