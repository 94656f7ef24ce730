#include "scenarios/run_recording.hpp"

#include "scenarios/estimator_bank.hpp"

namespace wb {

std::vector<EstimatorMetrics> score_recording(const RunRecording& recording, const MessageCatalog& catalog,
                                              const std::vector<EstimatorSpec>& specs, const NominalVehicle& nominal,
                                              const MetricsOptions& metrics) {
  EstimatorBank bank(catalog, DecoderOptions{}, specs, nominal, metrics);
  std::size_t next = 0;
  TruthSample truth;
  for (const RunRecording::Tick& tick : recording.ticks) {
    for (; next < tick.frames_end; ++next) bank.on_frame(recording.frames[next]);
    truth.t_s = tick.t_s;
    truth.mass_kg = tick.mass_kg;
    truth.grade_rad = tick.grade_rad;
    truth.rolling_resistance_coeff = tick.rolling_resistance_coeff;
    bank.on_tick(tick.t_s, truth, nullptr);
  }
  std::vector<EstimatorMetrics> out = bank.metrics();
  for (EstimatorMetrics& m : out) add_driving_context(m, recording.driving);
  return out;
}

}  // namespace wb
