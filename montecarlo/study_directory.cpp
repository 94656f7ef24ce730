#include "montecarlo/study_directory.hpp"

#include <nlohmann/json.hpp>

#include "core/staged_directory.hpp"

namespace wb {
namespace {

// The other factors: each key with its levels as the tables write them.
nlohmann::json factors_json(const StudyResult& result) {
  nlohmann::json factors = nlohmann::json::object();
  for (std::size_t f = 0; f < result.factor_keys.size(); ++f) factors[result.factor_keys[f]] = result.factor_levels[f];
  return factors;
}

}  // namespace
SweepOutcome sweep_to_directory(const StudySpec& study, int threads, const std::string& directory,
                                const StudyProgress& progress) {
  StagedDirectory dir(directory, {"runs.csv", "summary.csv", "study.json"});
  const StudyResult result = run_study(study, threads, progress);
  SweepOutcome outcome{summarise(result), result.factor_keys, 0};
  nlohmann::json failures = nlohmann::json::array();
  for (std::size_t i = 0; i < result.results.size(); ++i) {
    if (result.results[i].ok) continue;
    ++outcome.failed_runs;
    failures.push_back({{"run", i}, {"seed", result.plans[i].seed}, {"reason", result.results[i].failure}});
  }
  dir.write("runs.csv", [&](std::ostream& out) { write_runs_csv(out, result); });
  dir.write("summary.csv", [&](std::ostream& out) { write_summary_csv(out, outcome.cells, outcome.factor_keys); });
  dir.write("study.json", [&](std::ostream& out) {
    const nlohmann::json j = {{"study", study.name},
                              {"source", study.source_file},
                              {"master_seed", study.master_seed},
                              {"seeds_per_cell", study.seeds_per_cell},
                              {"payload_kg", study.payload_kg},
                              {"grade_pct", study.grade_pct.empty() ? nlohmann::json(nullptr) : nlohmann::json(study.grade_pct)},
                              {"factors", factors_json(result)},
                              {"runs", result.plans.size()},
                              {"failed_runs", failures}};
    out << j.dump(2) << '\n';
  });
  dir.commit();
  return outcome;
}

}  // namespace wb
