#include "montecarlo/regression_check.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <sstream>

#include "core/error.hpp"

namespace wb {
namespace {

using Verdict = StatisticChange::Verdict;

// A baseline of one cell whose statistics are given, the others NaN.
Baseline one_cell(std::map<std::string, double> stats) {
  Baseline b = make_baseline("s", {}, {});
  b.cells["payload_kg=0, estimator=e"] = std::move(stats);
  return b;
}

Verdict verdict_of(const std::string& statistic, double before, double now) {
  const std::vector<StatisticChange> c = compare_to_baseline(one_cell({{statistic, before}}), one_cell({{statistic, now}}));
  REQUIRE(c.size() == 1);
  return c.front().verdict;
}

}  // namespace

TEST_CASE("regress: a move within the tolerance is no change; beyond it, worse or better by the metric's direction", "[montecarlo]") {
  // final_mass_error_pct: signed, nearer 0 is better, tolerance 0.5 %.
  CHECK(verdict_of("mean_final_mass_error_pct", -2.0, -2.4) == Verdict::kSame);
  CHECK(verdict_of("mean_final_mass_error_pct", -2.0, -2.6) == Verdict::kRegressed);
  CHECK(verdict_of("mean_final_mass_error_pct", -2.0, -1.4) == Verdict::kImproved);
  CHECK(verdict_of("mean_final_mass_error_pct", -2.0, 2.6) == Verdict::kRegressed);  // the other side, farther
  // a share: higher is better
  CHECK(verdict_of("mean_valid_share", 0.9, 0.85) == Verdict::kRegressed);
  CHECK(verdict_of("p95_valid_share", 0.9, 0.95) == Verdict::kImproved);
  // a time: lower is better (30 s tolerance)
  CHECK(verdict_of("mean_time_to_5pct_s", 300.0, 320.0) == Verdict::kSame);
  CHECK(verdict_of("mean_time_to_5pct_s", 300.0, 340.0) == Verdict::kRegressed);
  // a NEES: nearer 1 by its logarithm (tolerance 0.5 of ln), so twice too cautious is as bad as twice over-confident
  CHECK(verdict_of("mean_mass_nees", 1.2, 0.8) == Verdict::kSame);
  CHECK(verdict_of("mean_mass_nees", 1.2, 2.5) == Verdict::kRegressed);
  CHECK(verdict_of("mean_mass_nees", 3.0, 1.1) == Verdict::kImproved);
  CHECK(verdict_of("mean_mass_nees", 0.1, 10.0) == Verdict::kSame);  // |ln| equal both ways
  // a signed error crossing zero is judged on its magnitude: −0.3 → +0.4 grew by 0.1 only
  CHECK(verdict_of("mean_final_mass_error_pct", -0.3, 0.4) == Verdict::kSame);
  // NaN: a value lost regresses, a value gained improves, none either way is the same
  CHECK(verdict_of("mean_time_to_5pct_s", 300.0, std::nan("")) == Verdict::kRegressed);
  CHECK(verdict_of("mean_time_to_5pct_s", std::nan(""), 300.0) == Verdict::kImproved);
  CHECK(verdict_of("mean_time_to_5pct_s", std::nan(""), std::nan("")) == Verdict::kSame);
}

TEST_CASE("regress: a lost cell regresses, a new one is reported, a tolerance of the baseline is used", "[montecarlo]") {
  Baseline before = one_cell({{"mean_final_mass_error_pct", 1.0}});
  before.tolerances["final_mass_error_pct"] = 2.0;
  Baseline now = make_baseline("s", {}, {});
  now.cells["payload_kg=5, estimator=e"] = {{"mean_final_mass_error_pct", 2.5}};
  const std::vector<StatisticChange> c = compare_to_baseline(before, now);
  REQUIRE(c.size() == 2);
  CHECK(c[0].verdict == Verdict::kRegressed);
  CHECK(c[0].why == "the study no longer has this cell");
  CHECK(c[1].cell == "payload_kg=5, estimator=e");
  CHECK(c[1].verdict == Verdict::kImproved);
  now.cells["payload_kg=0, estimator=e"] = {{"mean_final_mass_error_pct", 2.5}};  // +1.5, within the baseline's 2
  CHECK(compare_to_baseline(before, now)[0].verdict == Verdict::kSame);
}

TEST_CASE("regress: a baseline written is read back the same, NaN as null", "[montecarlo]") {
  Baseline b = one_cell({{"mean_final_mass_error_pct", -2.5}, {"p95_time_to_5pct_s", std::nan("")}});
  std::ostringstream out;
  write_baseline(out, b);
  CHECK(out.str().find("\"p95_time_to_5pct_s\": null") != std::string::npos);
  const Baseline r = parse_baseline(out.str(), "b.json");
  CHECK(r.study == "s");
  CHECK(r.cells.at("payload_kg=0, estimator=e").at("mean_final_mass_error_pct") == -2.5);
  CHECK(std::isnan(r.cells.at("payload_kg=0, estimator=e").at("p95_time_to_5pct_s")));
  CHECK(r.tolerances == b.tolerances);
}

TEST_CASE("regress: a malformed baseline is refused with its file, line and key", "[montecarlo]") {
  using Catch::Contains;
  CHECK_THROWS_WITH(parse_baseline("{\n  \"study\": \"s\",\n  oops\n}", "b.json"), Contains("b.json:3:") && Contains("not JSON"));
  CHECK_THROWS_WITH(parse_baseline("[]", "b.json"), Contains("expected a JSON object"));
  CHECK_THROWS_WITH(parse_baseline(R"({"study": "s", "tolerances": {"no_such": 1}, "cells": {}})", "b.json"),
                    Contains("key 'tolerances.no_such': no such metric"));
  CHECK_THROWS_WITH(parse_baseline(R"({"study": "s", "tolerances": {"valid_share": -1}, "cells": {}})", "b.json"),
                    Contains("expected a number ≥ 0"));
  CHECK_THROWS_WITH(parse_baseline(R"({"study": "s", "tolerances": {}, "cells": {"c": {"p50_valid_share": 1}}})", "b.json"),
                    Contains("key 'cells.c.p50_valid_share': expected mean_<metric> or p95_<metric>"));
  CHECK_THROWS_WITH(parse_baseline(R"({"study": "s", "tolerances": {}, "cells": {"c": {"mean_valid_share": "x"}}})", "b.json"),
                    Contains("expected a number or null"));
  CHECK_THROWS_WITH(read_baseline("/nonexistent/b.json"), Contains("cannot open the baseline"));
}

TEST_CASE("regress: JUnit XML has a test case per statistic and a failure per regression", "[montecarlo]") {
  const std::vector<StatisticChange> c = compare_to_baseline(one_cell({{"mean_final_mass_error_pct", -2.0}, {"mean_valid_share", 1.0}}),
                                                             one_cell({{"mean_final_mass_error_pct", -4.0}, {"mean_valid_share", 1.0}}));
  std::ostringstream out;
  write_junit(out, "s<1>", c);
  const std::string xml = out.str();
  CHECK(xml.find("<testsuite name=\"regress s&lt;1&gt;\" tests=\"2\" failures=\"1\">") != std::string::npos);
  CHECK(xml.find("name=\"mean_final_mass_error_pct\">\n      <failure message=\"-2 → -4 (worse by 2, tolerance 0.5)\"/>") != std::string::npos);
  CHECK(xml.find("name=\"mean_valid_share\"/>") != std::string::npos);
}

}  // namespace wb
