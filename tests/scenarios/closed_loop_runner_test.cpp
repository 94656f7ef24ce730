#include "scenarios/closed_loop_runner.hpp"

#include <catch2/catch.hpp>
#include <algorithm>
#include <sstream>

#include "scenarios/scenario_loader.hpp"
#include "tests/support/temp_dir.hpp"

namespace wb {

TEST_CASE("the same scenario and seed give the same run, another seed another", "[scenarios]") {
  ScenarioSpec s = load_scenario(test::library_dir() + "/truck_udds_hdv.toml");
  s.duration_s = 300.0;
  std::ostringstream a_truth, a_est, b_truth, b_est;
  const RunResult a = run_closed_loop(s, RunSinks{&a_truth, &a_est, nullptr, {}});
  const RunResult b = run_closed_loop(s, RunSinks{&b_truth, &b_est, nullptr, {}});
  REQUIRE(a.ok);
  CHECK(a_truth.str() == b_truth.str());
  CHECK(a_est.str() == b_est.str());
  s.seed = 2;
  std::ostringstream c_est;
  run_closed_loop(s, RunSinks{nullptr, &c_est, nullptr, {}});
  CHECK(c_est.str() != a_est.str());  // sensor noise follows the seed
}

TEST_CASE("traces have the documented columns and the metrics their ranges", "[scenarios]") {
  ScenarioSpec s = load_scenario(test::library_dir() + "/truck_udds_hdv.toml");
  s.duration_s = 120.0;
  s.metrics.score_after_s = 0.0;
  std::ostringstream truth, est;
  const RunResult r = run_closed_loop(s, RunSinks{&truth, &est, nullptr, {}});
  REQUIRE(r.ok);
  CHECK(truth.str().rfind(truth_csv_header(), 0) == 0);
  CHECK(est.str().rfind(estimates_csv_header(), 0) == 0);
  // One row per trace period plus the header.
  const auto lines = [](const std::string& text) { return std::count(text.begin(), text.end(), '\n'); };
  CHECK(lines(truth.str()) == 1 + 1200);
  CHECK(lines(est.str()) == 1 + 1200);
  REQUIRE(r.metrics.size() == 1);
  CHECK(r.metrics[0].share_within_10pct >= 0.0);
  CHECK(r.metrics[0].share_within_10pct <= r.metrics[0].valid_share);
  CHECK(r.frames > 0);
}

}  // namespace wb
