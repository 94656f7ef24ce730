#include "scenarios/run_recording.hpp"

#include <catch2/catch.hpp>
#include <cmath>

#include "scenarios/closed_loop_runner.hpp"
#include "scenarios/scenario_loader.hpp"
#include "tests/support/shipped_drive.hpp"

namespace wb {

TEST_CASE("a recording scores the estimators bit for bit as the closed loop did", "[montecarlo][tuning]") {
  const ScenarioSpec s = test::shipped("truck_udds_hdv");
  RunRecording recording;
  RunSinks sinks;
  sinks.recording = &recording;
  const RunResult r = run_closed_loop(s, sinks);
  REQUIRE(r.ok);
  CHECK(recording.frames.size() == r.frames);
  const std::vector<EstimatorMetrics> again =
      score_recording(recording, message_catalog(s.vehicle.catalog), s.estimators, nominal_vehicle(s.vehicle), s.metrics);
  REQUIRE(again.size() == 1);
  for (const MetricField& f : metric_fields()) {
    INFO(f.name);
    const double a = r.metrics[0].*f.member, b = again[0].*f.member;
    CHECK(((std::isnan(a) && std::isnan(b)) || a == b));
  }
  CHECK(again[0].nan_reasons == r.metrics[0].nan_reasons);
}

}  // namespace wb
