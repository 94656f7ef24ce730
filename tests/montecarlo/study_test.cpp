#include "montecarlo/study.hpp"

#include <catch2/catch.hpp>
#include <set>
#include <sstream>

#include "montecarlo/study_tables.hpp"
#include "tests/support/temp_dir.hpp"

namespace wb {
namespace {

StudySpec small_study() {
  StudySpec s = load_study(test::library_dir() + "/truck_mass_grade_demo.toml");
  s.base.duration_s = 150.0;
  s.payload_kg = {0.0, 11000.0};
  s.grade_pct = {0.0, 3.0};
  s.seeds_per_cell = 2;
  return s;
}

std::string runs_csv(const StudyResult& r) {
  std::ostringstream out;
  write_runs_csv(out, r);
  return out.str();
}

}  // namespace

TEST_CASE("the demo study loads: a 3 x 3 grid with 3 seeds per cell", "[montecarlo]") {
  const StudySpec s = load_study(test::library_dir() + "/truck_mass_grade_demo.toml");
  CHECK(s.payload_kg.size() == 3);
  CHECK(s.grade_pct.size() == 3);
  const auto plans = plan_runs(s);
  REQUIRE(plans.size() == 27);
  std::set<std::uint64_t> seeds;
  for (const RunPlan& p : plans) seeds.insert(p.seed);
  CHECK(seeds.size() == plans.size());  // every run has its own seed
}

TEST_CASE("a study gives byte-identical runs.csv on 1 and 2 threads", "[montecarlo]") {
  const StudySpec s = small_study();
  const StudyResult one = run_study(s, 1);
  const StudyResult two = run_study(s, 2);
  CHECK(runs_csv(one) == runs_csv(two));
  std::ostringstream a, b;
  write_summary_csv(a, summarise(one));
  write_summary_csv(b, summarise(two));
  CHECK(a.str() == b.str());
}

TEST_CASE("a run's factors reach its scenario and the summary groups replicates", "[montecarlo]") {
  const StudySpec s = small_study();
  const auto plans = plan_runs(s);
  const ScenarioSpec last = scenario_for(s, plans.back());
  CHECK(last.truth.payload_kg == 11000.0);
  CHECK(last.road_grade_rad.front() == Approx(std::atan(0.03)));
  CHECK(last.seed == plans.back().seed);
  const StudyResult r = run_study(s, 2);
  const auto cells = summarise(r);
  REQUIRE(cells.size() == 4);
  for (const CellSummary& c : cells) CHECK(c.runs == 2);
  CHECK(cells.back().true_mass_kg == 7500.0 + 11000.0);
}

TEST_CASE("a malformed study is rejected with its location", "[montecarlo]") {
  test::TempDir dir;
  const std::string path = dir.write("study.toml", "[study]\nname = \"x\"\nscenario = \"" + test::library_dir() +
                                                       "/truck_udds_hdv.toml\"\n[factors]\npayload_kg = [0, -5]\n");
  CHECK_THROWS_WITH(load_study(path), Catch::Contains(path + ":5:") && Catch::Contains("factors.payload_kg[1]"));
}

}  // namespace wb
