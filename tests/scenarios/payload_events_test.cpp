// Payload events: the true mass changes at the stop the scenario names, while the vehicle stands,
// and nowhere else; the metrics time how each estimator settles on the new mass.

#include <catch2/catch.hpp>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "scenarios/closed_loop_runner.hpp"
#include "scenarios/run_metrics.hpp"
#include "scenarios/scenario_loader.hpp"
#include "tests/support/shipped_drive.hpp"

namespace wb {
namespace {

struct Row {
  double t_s, speed_mps, mass_kg, target_mps;
};

// truth.csv's rows: t_s, speed_mps, mass_kg and target_speed_mps (columns 1, 3, 5 and 14).
std::vector<Row> truth_rows(const std::string& csv) {
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);  // header
  std::vector<Row> rows;
  while (std::getline(in, line)) {
    std::vector<double> f;
    std::istringstream fields(line);
    for (std::string x; std::getline(fields, x, ',');) f.push_back(std::stod(x));
    rows.push_back({f[0], f[2], f[4], f[13]});
  }
  return rows;
}

}  // namespace

TEST_CASE("a cycle's stops are where its target reaches 0 after moving, to where it leaves 0", "[drivers]") {
  const DriveCycle cycle("c", LinearTable({0, 10, 20, 30, 40, 50, 60, 70}, {0, 0, 5, 0, 0, 5, 5, 0}));
  const std::vector<CycleStop> stops = cycle.stops();
  REQUIRE(stops.size() == 2);  // the standstill before the start is none
  CHECK(stops[0].start_s == 30.0);
  CHECK(stops[0].end_s == 40.0);
  CHECK(stops[1].start_s == 70.0);
  CHECK(stops[1].end_s == 70.0);  // the final stop runs to the cycle's end
}

TEST_CASE("a payload event changes the plant's mass at its stop, standing, and nowhere else", "[scenarios][payload]") {
  ScenarioSpec s = test::shipped("truck_udds_hdv");
  s.trace_period_s = s.tick_s;
  s.payload_events = {{2, 2500.0}, {4, -1200.0}};
  const std::vector<CycleStop> stops = s.cycle->stops();
  REQUIRE(stops.size() >= 4);
  std::ostringstream truth;
  RunSinks sinks;
  sinks.truth_csv = &truth;
  const RunResult r = run_closed_loop(s, sinks);
  REQUIRE(r.ok);
  REQUIRE(r.payload_event_times_s.size() == 2);
  const std::vector<Row> rows = truth_rows(truth.str());
  std::vector<std::size_t> changes;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    if (rows[i].mass_kg != rows[i - 1].mass_kg) changes.push_back(i);
  }
  REQUIRE(changes.size() == 2);
  for (std::size_t e = 0; e < 2; ++e) {
    const Row& before = rows[changes[e] - 1];  // the tick the event happened at: it starts there
    const Row& after = rows[changes[e]];
    const CycleStop& stop = stops[static_cast<std::size_t>(s.payload_events[e].stop - 1)];
    CAPTURE(e, before.t_s);
    CHECK(r.payload_event_times_s[e] == Approx(before.t_s).margin(1e-9));
    CHECK(before.t_s >= stop.start_s);
    CHECK(before.t_s <= stop.end_s);
    CHECK(before.speed_mps == 0.0);  // standing
    CHECK(before.target_mps == 0.0);
    CHECK(after.mass_kg - before.mass_kg == Approx(s.payload_events[e].mass_change_kg).margin(0.1));
  }
  CHECK(rows.back().mass_kg - rows.front().mass_kg == Approx(1300.0).margin(0.1));
  // One settling time per change for the estimator.
  REQUIRE(r.metrics.size() == 1);
  CHECK(r.metrics[0].reconverge_5pct_s.size() == 2);
}

TEST_CASE("the settling time after a change of the true mass is timed against the new mass", "[scenarios][payload]") {
  MetricsAccumulator m(MetricsOptions{});
  TruthSample truth;
  Estimate estimate;
  estimate.mass_kg.valid = true;
  // 10 000 kg, estimated right; at 10 s the truth becomes 12 000 kg; the estimate moves to it at
  // 100 kg/s from 12 s, so it is within 5 % (11 400 kg) from 26 s on: 16 s after the change.
  for (int k = 0; k <= 6000; ++k) {
    truth.t_s = 0.01 * k;
    truth.mass_kg = truth.t_s < 10.0 ? 10000.0 : 12000.0;
    estimate.mass_kg.value = std::min(12000.0, 10000.0 + std::max(0.0, truth.t_s - 12.0) * 100.0);
    m.add(truth, estimate);
  }
  const EstimatorMetrics r = m.result();
  REQUIRE(r.reconverge_5pct_s.size() == 1);
  CHECK(r.reconverge_5pct_s[0] == Approx(16.0).margin(0.011));
  CHECK(r.nan_reasons.count("reconverge_5pct_s") == 0);
  // An estimate that stays on the old mass never settles: NaN, with its reason.
  MetricsAccumulator stuck(MetricsOptions{});
  for (int k = 0; k <= 3000; ++k) {
    truth.t_s = 0.01 * k;
    truth.mass_kg = truth.t_s < 10.0 ? 10000.0 : 12000.0;
    estimate.mass_kg.value = 10000.0;
    stuck.add(truth, estimate);
  }
  const EstimatorMetrics s = stuck.result();
  REQUIRE(s.reconverge_5pct_s.size() == 1);
  CHECK(std::isnan(s.reconverge_5pct_s[0]));
  CHECK(s.nan_reasons.count("reconverge_5pct_s") == 1);
}

}  // namespace wb
