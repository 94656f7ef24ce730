#include "scenarios/closed_loop_runner.hpp"

#include <catch2/catch.hpp>
#include <algorithm>
#include <fstream>
#include <sstream>

#include "scenarios/scenario_loader.hpp"
#include "tests/support/temp_dir.hpp"

namespace wb {
namespace {

RunSinks traces(std::ostream* truth_csv, std::ostream* estimates_csv) {
  RunSinks sinks;
  sinks.truth_csv = truth_csv;
  sinks.estimates_csv = estimates_csv;
  return sinks;
}

// The column names of the table under the heading `### <file>` of docs/outputs.md: the
// documentation a user reads, not the code that writes the header.
std::string documented_header(const std::string& file) {
  std::ifstream in(std::string(WB_SOURCE_DIR) + "/docs/outputs.md");
  std::string line, header;
  bool in_section = false;
  while (std::getline(in, line)) {
    if (line.rfind("### ", 0) == 0) in_section = line == "### " + file;
    if (!in_section || line.rfind("| `", 0) != 0) continue;
    const std::size_t open = line.find('`'), close = line.find('`', open + 1);
    header += (header.empty() ? "" : ",") + line.substr(open + 1, close - open - 1);
  }
  return header + "\n";
}

std::string first_line(const std::string& text) { return text.substr(0, text.find('\n') + 1); }

}  // namespace

TEST_CASE("the same scenario and seed give the same run, another seed another", "[scenarios]") {
  ScenarioSpec s = load_scenario(test::library_dir() + "/truck_udds_hdv.toml");
  s.duration_s = 300.0;
  std::ostringstream a_truth, a_est, b_truth, b_est;
  const RunResult a = run_closed_loop(s, traces(&a_truth, &a_est));
  const RunResult b = run_closed_loop(s, traces(&b_truth, &b_est));
  REQUIRE(a.ok);
  CHECK(a_truth.str() == b_truth.str());
  CHECK(a_est.str() == b_est.str());
  s.seed = 2;
  std::ostringstream c_est;
  run_closed_loop(s, traces(nullptr, &c_est));
  CHECK(c_est.str() != a_est.str());  // sensor noise follows the seed
}

TEST_CASE("traces have the documented columns and the metrics their ranges", "[scenarios]") {
  ScenarioSpec s = load_scenario(test::library_dir() + "/truck_udds_hdv.toml");
  s.duration_s = 120.0;
  s.metrics.score_after_s = 0.0;
  std::ostringstream truth, est;
  const RunResult r = run_closed_loop(s, traces(&truth, &est));
  REQUIRE(r.ok);
  CHECK(first_line(truth.str()) == documented_header("truth.csv"));
  CHECK(first_line(est.str()) == documented_header("estimates.csv"));
  CHECK(documented_header("truth.csv").size() > 100);  // the docs' table was found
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
