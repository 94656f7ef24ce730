#include "montecarlo/tuning.hpp"

#include <catch2/catch.hpp>
#include <cmath>

#include "core/error.hpp"
#include "scenarios/closed_loop_runner.hpp"
#include "scenarios/scenario_loader.hpp"

namespace wb {
namespace {

std::string example(const std::string& file) { return std::string(WB_SOURCE_TESTS_DIR) + "/montecarlo/tune/" + file; }

}  // namespace

TEST_CASE("the box search finds a smooth objective's known minimum", "[montecarlo][tuning]") {
  // (x − 0.3)² + 4·(y + 0.7)² + 1 on [−1, 1]²: the minimum 1 at (0.3, −0.7).
  int calls = 0;
  const auto f = [&](const std::vector<double>& x) {
    ++calls;
    return (x[0] - 0.3) * (x[0] - 0.3) + 4.0 * (x[1] + 0.7) * (x[1] + 0.7) + 1.0;
  };
  const std::vector<double> best = minimize_in_box(f, {-1.0, -1.0}, {1.0, 1.0}, 200);
  CHECK(best[0] == Approx(0.3).margin(1e-3));
  CHECK(best[1] == Approx(-0.7).margin(1e-3));
  CHECK(calls <= 200 + 2);  // the budget (NLopt may end a search one evaluation late)
}

TEST_CASE("tuning a mis-set forgetting factor lowers the P95 mass error below the mis-set value's", "[montecarlo][tuning]") {
  const StudySpec study = load_study(example("study.toml"));
  TuningOptions o;
  o.estimator = "mff";
  o.parameters = {{"lambda_mass", 0.95, 1.0}};
  o.metric = "final_mass_error_pct";
  o.trials = 16;
  o.threads = 2;
  const TuningResult r = tune(study, o);
  REQUIRE(r.trials.size() >= 16);
  CHECK(r.default_values == std::vector<double>{0.95});
  const TuningTrial& best = r.trials[r.best];
  CAPTURE(r.default_objective, best.objective, best.values[0]);
  // 0.95 forgets 1/m in about 2 s of updates: the P95 of |final error| is many percent; the
  // search must find a longer memory that does better by at least half.
  CHECK(best.objective < 0.5 * r.default_objective);
  CHECK(best.values[0] > 0.95);
}

TEST_CASE("a tuning request the study cannot take is refused before any run", "[montecarlo][tuning]") {
  using Catch::Contains;
  const StudySpec study = load_study(example("study.toml"));
  TuningOptions o;
  o.estimator = "mff";
  o.parameters = {{"lambda_mass", 0.95, 1.0}};
  o.metric = "final_mass_error_pct";
  check_tuning(study, o);
  TuningOptions bad = o;
  bad.estimator = "kalman";
  CHECK_THROWS_WITH(check_tuning(study, bad), Contains("--estimator kalman: the base scenario has no [[estimator]] of that name; it has mff"));
  bad = o;
  bad.parameters = {{"lambda_mass", 0.5, 1.0}};
  CHECK_THROWS_WITH(check_tuning(study, bad), Contains("expected low < high within [0.9, 1]"));
  bad.parameters = {{"no_such", 0.0, 1.0}};
  CHECK_THROWS_WITH(check_tuning(study, bad), Contains("--param no_such: not a number parameter of rls_mff"));
  bad = o;
  bad.metric = "speed";
  CHECK_THROWS_WITH(check_tuning(study, bad), Contains("--objective speed: no such metric"));
  bad = o;
  bad.statistic = "p99";
  CHECK_THROWS_WITH(check_tuning(study, bad), Contains("expected mean, p50 or p95"));
}

}  // namespace wb
