#include "montecarlo/tuning.hpp"

#include <nlopt.hpp>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>

#include "core/error.hpp"
#include "core/interrupt.hpp"
#include "core/parameter_check.hpp"
#include "montecarlo/study_tables.hpp"
#include "scenarios/scenario.hpp"

namespace wb {
namespace {

const MetricField& metric_named(const std::string& name) {
  if (const MetricField* f = find_metric(name)) return *f;
  std::string known;
  for (const MetricField& f : metric_fields()) known += (known.empty() ? "" : ", ") + std::string(f.name);
  throw InputError("--objective " + name + ": no such metric; the metrics are " + known);
}

double run_badness(const MetricField& f, double value) { return std::isfinite(value) ? badness(f.better, value) : kMissingPenalty; }

double statistic_of(const std::string& statistic, std::vector<double> values) {
  if (statistic == "mean") {
    double sum = 0.0;
    for (const double v : values) sum += v;
    return values.empty() ? kMissingPenalty : sum / static_cast<double>(values.size());
  }
  return nearest_rank_percentile(std::move(values), statistic == "p50" ? 50.0 : 95.0);
}

std::size_t estimator_index(const ScenarioSpec& s, const std::string& name) {
  for (std::size_t i = 0; i < s.estimators.size(); ++i) {
    if (s.estimators[i].name == name) return i;
  }
  std::string known;
  for (const EstimatorSpec& e : s.estimators) known += (known.empty() ? "" : ", ") + e.name;
  throw InputError("--estimator " + name + ": the base scenario has no [[estimator]] of that name; it has " + known);
}

// One run, simulated once, to be scored again with other parameters.
struct CachedRun {
  ScenarioSpec scenario;
  RunRecording recording;
};

}  // namespace

void check_tuning(const StudySpec& study, const TuningOptions& o) {
  const EstimatorSpec& e = study.base.estimators[estimator_index(study.base, o.estimator)];
  const EstimatorInfo& info = *find_estimator(e.type);
  if (o.parameters.empty()) throw InputError("--param: give at least one KEY=LOW:HIGH to search");
  for (const TuningParameter& p : o.parameters) {
    const ParameterSpec* spec = find_parameter(info, p.key);
    if (spec == nullptr || (spec->kind != ParameterKind::kNumber && spec->kind != ParameterKind::kInteger)) {
      throw InputError("--param " + p.key + ": not a number parameter of " + e.type + " (weighbridge list estimators)");
    }
    if (!(p.low < p.high) || p.low < spec->min || p.high > spec->max) {
      throw InputError("--param " + p.key + "=" + format_number(p.low) + ":" + format_number(p.high) + ": expected low < high within [" +
                       format_number(spec->min) + ", " + format_number(spec->max) + "]");
    }
  }
  metric_named(o.metric);
  if (o.statistic != "mean" && o.statistic != "p50" && o.statistic != "p95") {
    throw InputError("--statistic " + o.statistic + ": expected mean, p50 or p95");
  }
  if (o.trials < 4) throw InputError("--trials " + std::to_string(o.trials) + ": at least 4");
}

std::vector<double> minimize_in_box(const std::function<double(const std::vector<double>&)>& objective,
                                    const std::vector<double>& low, const std::vector<double>& high, int evaluations) {
  const auto n = static_cast<unsigned>(low.size());
  // NLopt turns whatever an objective throws into "nlopt failure": the objective's exception is
  // kept, NLopt stopped, and the exception thrown again here (an interrupt, an internal error).
  struct Call {
    const std::function<double(const std::vector<double>&)>& objective;
    std::exception_ptr error;
  } state{objective, nullptr};
  const auto call = [](const std::vector<double>& x, std::vector<double>&, void* data) {
    Call& c = *static_cast<Call*>(data);
    try {
      return c.objective(x);
    } catch (...) {
      c.error = std::current_exception();
      throw nlopt::forced_stop();
    }
  };
  const auto run = [&](nlopt::opt& opt, std::vector<double>& x, double& best) {
    try {
      opt.optimize(x, best);
    } catch (const nlopt::roundoff_limited&) {  // it stopped where it could do no better: x is its best
    } catch (const nlopt::forced_stop&) {
    }
    if (state.error) std::rethrow_exception(state.error);
  };
  const int global_evaluations = std::max(1, evaluations * 7 / 10);
  nlopt::opt global(nlopt::GN_DIRECT_L, n);
  global.set_lower_bounds(low);
  global.set_upper_bounds(high);
  global.set_min_objective(call, &state);
  global.set_maxeval(global_evaluations);
  std::vector<double> x(n);
  for (unsigned i = 0; i < n; ++i) x[i] = 0.5 * (low[i] + high[i]);
  double best = 0.0;
  run(global, x, best);
  nlopt::opt local(nlopt::LN_SBPLX, n);
  local.set_lower_bounds(low);
  local.set_upper_bounds(high);
  local.set_min_objective(call, &state);
  local.set_maxeval(std::max(1, evaluations - global_evaluations));
  run(local, x, best);
  return x;
}

TuningResult tune(const StudySpec& study, const TuningOptions& o, const std::function<void(int)>& progress) {
  check_tuning(study, o);
  const MetricField& metric = metric_named(o.metric);
  const std::vector<RunPlan> plans = plan_runs(study);
  std::vector<CachedRun> runs(plans.size());
  tbb::task_arena arena(o.threads);
  const auto start = std::chrono::steady_clock::now();
  arena.execute([&] {
    tbb::parallel_for(std::size_t{0}, plans.size(), [&](std::size_t i) {
      runs[i].scenario = scenario_for(study, plans[i]);
      RunSinks sinks;
      sinks.recording = &runs[i].recording;
      run_closed_loop(runs[i].scenario, sinks);
    });
  });
  TuningResult result;
  result.runs = runs.size();
  result.simulate_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const std::size_t index = estimator_index(study.base, o.estimator);

  // The objective at `values`: the estimator alone, with them, on every run (in parallel, into its
  // slot, so the statistic does not depend on the threads).
  const EstimatorInfo& info = *find_estimator(study.base.estimators[index].type);
  std::vector<bool> whole;  // the whole-number parameters, scored (and recorded) rounded
  for (const TuningParameter& p : o.parameters) whole.push_back(find_parameter(info, p.key)->kind == ParameterKind::kInteger);
  const auto scored_values = [&](std::vector<double> x) {
    for (std::size_t k = 0; k < x.size(); ++k) x[k] = whole[k] ? std::round(x[k]) : x[k];
    return x;
  };
  const auto evaluate = [&](const std::vector<double>& values) {
    check_interrupt();
    std::vector<double> bad(runs.size());
    arena.execute([&] {
      tbb::parallel_for(std::size_t{0}, runs.size(), [&](std::size_t i) {
        const CachedRun& run = runs[i];
        if (!run.recording.ok) {
          bad[i] = kMissingPenalty;
          return;
        }
        EstimatorSpec e = run.scenario.estimators[index];
        for (std::size_t k = 0; k < values.size(); ++k) e.parameters.set(o.parameters[k].key, values[k]);
        double v = kMissingPenalty;
        try {
          const std::vector<EstimatorMetrics> m = score_recording(run.recording, message_catalog(run.scenario.vehicle.catalog), {e},
                                                                  nominal_vehicle(run.scenario.vehicle), run.scenario.metrics);
          v = m.front().*metric.member;
        } catch (const InputError&) {  // a combination the estimator refuses (p0 above its clamp...)
        }
        bad[i] = run_badness(metric, v);
      });
    });
    return statistic_of(o.statistic, bad);
  };

  for (const TuningParameter& p : o.parameters) result.default_values.push_back(study.base.estimators[index].parameters.number(p.key));
  const auto trials_start = std::chrono::steady_clock::now();
  result.default_objective = evaluate(result.default_values);
  std::vector<double> low, high;
  for (const TuningParameter& p : o.parameters) {
    low.push_back(p.low);
    high.push_back(p.high);
  }
  minimize_in_box(
      [&](const std::vector<double>& x) {
        const std::vector<double> values = scored_values(x);
        const double objective = evaluate(values);
        result.trials.push_back({values, objective});
        if (progress) progress(static_cast<int>(result.trials.size()));
        return objective;
      },
      low, high, o.trials);
  result.trials_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - trials_start).count();
  for (std::size_t i = 1; i < result.trials.size(); ++i) {
    if (result.trials[i].objective < result.trials[result.best].objective) result.best = i;
  }
  return result;
}

}  // namespace wb
