#include "montecarlo/study_directory.hpp"

#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/staged_directory.hpp"

namespace wb {
namespace {

void write_file(const std::string& path, const std::string& what, const std::function<void(std::ostream&)>& fill) {
  std::ofstream out(path);
  if (!out) throw InputError("cannot write '" + path + "'");
  fill(out);
  out.close();
  if (!out) throw InputError("writing " + what + " failed (disk full?)");
}

}  // namespace

SweepOutcome sweep_to_directory(const StudySpec& study, int threads, const std::string& directory) {
  StagedDirectory dir(directory);
  const StudyResult result = run_study(study, threads);
  SweepOutcome outcome{summarise(result), 0};
  nlohmann::json failures = nlohmann::json::array();
  for (std::size_t i = 0; i < result.results.size(); ++i) {
    if (result.results[i].ok) continue;
    ++outcome.failed_runs;
    failures.push_back({{"run", i}, {"seed", result.plans[i].seed}, {"reason", result.results[i].failure}});
  }
  write_file(dir.file("runs.csv"), "runs.csv", [&](std::ostream& out) { write_runs_csv(out, result); });
  write_file(dir.file("summary.csv"), "summary.csv", [&](std::ostream& out) { write_summary_csv(out, outcome.cells); });
  write_file(dir.file("study.json"), "study.json", [&](std::ostream& out) {
    const nlohmann::json j = {{"study", study.name},
                              {"source", study.source_file},
                              {"master_seed", study.master_seed},
                              {"seeds_per_cell", study.seeds_per_cell},
                              {"payload_kg", study.payload_kg},
                              {"grade_pct", study.grade_pct},
                              {"runs", result.plans.size()},
                              {"failed_runs", failures}};
    out << j.dump(2) << '\n';
  });
  dir.commit();
  return outcome;
}

}  // namespace wb
