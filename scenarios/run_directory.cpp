#include "scenarios/run_directory.hpp"

#include <fstream>
#include <nlohmann/json.hpp>

#include "can/dbc_writer.hpp"
#include "core/error.hpp"
#include "core/staged_directory.hpp"
#include "scenarios/scenario_writer.hpp"

namespace wb {
namespace {

std::ofstream open_output(const std::string& path) {
  std::ofstream out(path);
  if (!out) throw InputError("cannot write '" + path + "'");
  return out;
}

nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json metrics_json(const ScenarioSpec& scenario, const RunResult& r) {
  nlohmann::json j;
  j["scenario"] = scenario.name;
  j["seed"] = scenario.seed;
  j["status"] = r.ok ? "ok" : "failed";
  j["failure"] = r.failure;
  j["simulated_s"] = r.simulated_s;
  j["true_mass_kg"] = r.true_mass_kg;
  j["frames"] = r.frames;
  j["integrator_steps"] = r.integrator_steps;
  nlohmann::json estimators = nlohmann::json::object();
  for (std::size_t i = 0; i < r.metrics.size(); ++i) {
    nlohmann::json m;
    for (const MetricField& f : metric_fields()) m[f.name] = number_or_null(r.metrics[i].*f.member);
    estimators[r.estimator_names[i]] = m;
  }
  j["estimators"] = estimators;
  return j;
}

}  // namespace

RunResult run_to_directory(const ScenarioSpec& scenario, const std::string& directory) {
  StagedDirectory dir(directory);
  {
    std::ofstream resolved = open_output(dir.file("scenario.resolved.toml"));
    write_resolved_scenario(resolved, scenario);
    std::ofstream dbc = open_output(dir.file("bus.dbc"));
    write_dbc(dbc);
  }
  std::ofstream truth = open_output(dir.file("truth.csv"));
  std::ofstream estimates = open_output(dir.file("estimates.csv"));
  std::ofstream log = open_output(dir.file("bus.log"));
  CandumpWriter bus_log(log);
  const RunResult result = run_closed_loop(scenario, RunSinks{&truth, &estimates, &bus_log});
  for (std::ofstream* f : {&truth, &estimates, &log}) {
    f->close();
    if (!*f) throw InputError("writing the traces into '" + directory + "' failed (disk full?)");
  }
  std::ofstream metrics = open_output(dir.file("metrics.json"));
  metrics << metrics_json(scenario, result).dump(2) << '\n';
  metrics.close();
  dir.commit();
  return result;
}

}  // namespace wb
