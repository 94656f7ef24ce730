// Runs a scenario whose [[estimator]] tables may name flat_road_mass (registered in
// flat_road_mass.cpp, linked into this program) beside the shipped estimators, and prints each
// one's metrics.

#include <cstdio>
#include <exception>

#include "core/error.hpp"
#include "scenarios/closed_loop_runner.hpp"
#include "scenarios/scenario_loader.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: custom_estimator SCENARIO.toml\n");
    return 2;
  }
  try {
    const wb::ScenarioSpec scenario = wb::load_scenario(argv[1]);
    const wb::RunResult r = wb::run_closed_loop(scenario);
    for (std::size_t i = 0; i < r.estimator_names.size(); ++i) {
      const wb::EstimatorMetrics& m = r.metrics[i];
      std::printf("%-16s final mass error %+.2f %%, RMS %.2f %%, valid %.0f %% of the scored time\n",
                  r.estimator_names[i].c_str(), m.final_mass_error_pct, m.rms_mass_error_pct, 100.0 * m.valid_share);
    }
    return 0;
  } catch (const wb::InputError& e) {
    std::fprintf(stderr, "custom_estimator: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "custom_estimator: %s\n", e.what());
    return 3;
  }
}
