// The diesel bus's transmission, brake and weight messages (ETC1, EBC1, EBC2, CVW): their
// identifiers and rates, each signal decoded within half its step of the truth, and the fields
// no sensor feeds sent as not available.

#include <catch2/catch.hpp>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "bus_test_support.hpp"
#include "can/can_bus.hpp"
#include "can/can_decoder.hpp"
#include "can/j1939_codec.hpp"

namespace wb {
namespace {

constexpr double kFinalDrive = 4.1;
constexpr double kSlip = 0.03;

// A truck pulling up a ramp: the driven wheels 3 % ahead of the front axle, the brake pedal moving,
// the driveline opening every other 5 s; continuous quantities linear in time (interpolation exact).
TruthSample chassis_truth(double t_s) {
  TruthSample truth = test::ramp_truth(t_s);
  truth.front_wheel_speed_radps = truth.speed_mps / test::kWheelRadiusM;
  truth.wheel_speed_radps = (1.0 + kSlip) * truth.front_wheel_speed_radps;
  truth.output_shaft_speed_radps = truth.wheel_speed_radps * kFinalDrive;
  truth.brake_demand = 0.1 + 0.02 * t_s;
  truth.driveline_engaged = static_cast<int>(t_s / 5.0) % 2 == 0;
  truth.mass_kg = 18254.0;
  return truth;
}

const MessageSpec& message(const char* key) { return test::truck_catalog().messages()[test::message_index(key)]; }

}  // namespace

TEST_CASE("ETC1, EBC1, EBC2 and CVW go out with J1939's identifiers from the transmission and the brakes",
          "[can][catalog]") {
  CHECK(message("etc1").can_id == 0x0CF00203u);  // J1939-71's identifiers
  CHECK(message("ebc1").can_id == 0x18F0010Bu);
  CHECK(message("ebc2").can_id == 0x18FEBF0Bu);
  CHECK(message("cvw").can_id == 0x18FE700Bu);
  CHECK(message("etc1").period_s == 0.010);
  CHECK(message("ebc1").period_s == 0.100);
  CHECK(message("ebc2").period_s == 0.100);
  CHECK(message("cvw").period_s == 1.0);
  const MessageCatalog& c = test::truck_catalog();
  CHECK(c.feeding(bus_signal::kOutputShaftSpeed)->spn == 191);
  CHECK(c.feeding(bus_signal::kDrivelineEngaged)->spn == 560);
  CHECK(c.feeding(bus_signal::kBrakePedal)->spn == 521);
  CHECK(c.feeding(bus_signal::kFrontAxleSpeed)->spn == 904);
  CHECK(c.feeding(bus_signal::kRearLeftWheelRelativeSpeed)->spn == 907);
  CHECK(c.feeding(bus_signal::kGrossCombinationWeight)->spn == 1760);
  // SPN 905-910: 1/16 km/h per bit from −7.8125 km/h, so raw 125 is 0 and the range is ±7.8125 km/h.
  const SignalSpec& relative = *c.feeding(bus_signal::kFrontLeftWheelRelativeSpeed);
  CHECK(relative.offset + 125.0 * relative.factor == 0.0);
  CHECK(relative.max == 7.8125);
}

TEST_CASE("with ideal sensors the chassis signals decode within half a step of the truth", "[can][catalog]") {
  CanBus bus = test::truck_bus(test::truck_bus_options(), test::noise_free(), 2000.0, 7);
  CanDecoder decoder(test::truck_catalog());
  test::NamedSnapshot snapshot;
  std::map<std::string, int> count;
  std::vector<CanFrame> frames;
  constexpr double kTickS = 0.01;
  constexpr double kDurationS = 20.0;
  const double half_kmh_256 = kKmhToMps / 256.0 / 2.0, half_kmh_16 = kKmhToMps / 16.0 / 2.0;
  TruthSample before = chassis_truth(0.0);
  for (int k = 1; k <= static_cast<int>(kDurationS / kTickS + 0.5); ++k) {
    const TruthSample after = chassis_truth(k * kTickS);
    frames.clear();
    bus.emit(before, after, frames);
    for (const CanFrame& f : frames) {
      decoder.decode(f, snapshot);
      if (test::is_bam_packet(f) || pgn_of_can_id(f.id) == j1939_tp::kConnectionManagementPgn) continue;
      const MessageSpec& m = test::truck_catalog().messages()[test::message_of(f)];
      ++count[m.name];
      const TruthSample truth = chassis_truth(f.t_s);
      if (m.name == "ETC1") {
        CHECK(snapshot.value(bus_signal::kOutputShaftSpeed) ==
              Approx(truth.output_shaft_speed_radps).margin(0.125 * kRpmToRadPerS / 2 + 1e-9));
        // a state is the one the plant held over the tick: its end's (interpolate_truth)
        CHECK(snapshot.value(bus_signal::kDrivelineEngaged) == (after.driveline_engaged ? 1.0 : 0.0));
        CHECK(unpack_bits(f.data, 40, 16) == 0xFFFFu);  // input shaft speed: no sensor, not available
      }
      if (m.name == "EBC1") CHECK(snapshot.value(bus_signal::kBrakePedal) == Approx(truth.brake_demand).margin(0.002 + 1e-9));
      if (m.name == "EBC2") {
        const double slip_mps = (truth.wheel_speed_radps - truth.front_wheel_speed_radps) * test::kWheelRadiusM;
        CHECK(snapshot.value(bus_signal::kFrontAxleSpeed) == Approx(truth.speed_mps).margin(half_kmh_256 + 1e-9));
        CHECK(snapshot.value(bus_signal::kFrontLeftWheelRelativeSpeed) == 0.0);
        CHECK(snapshot.value(bus_signal::kFrontRightWheelRelativeSpeed) == 0.0);
        CHECK(snapshot.value(bus_signal::kRearLeftWheelRelativeSpeed) == Approx(slip_mps).margin(half_kmh_16 + 1e-9));
        CHECK(snapshot.value(bus_signal::kRearRightWheelRelativeSpeed) == Approx(slip_mps).margin(half_kmh_16 + 1e-9));
        CHECK(unpack_bits(f.data, 48, 16) == 0xFFFFu);  // rear axle 2: the 4x2 truck has none
      }
      if (m.name == "CVW") {
        CHECK(snapshot.value(bus_signal::kGrossCombinationWeight) == Approx(truth.mass_kg).margin(5.0));
        CHECK(unpack_bits(f.data, 0, 16) == 0xFFFFu);  // powered vehicle weight: not available
      }
    }
    before = after;
  }
  // Each at its rate over the 20 s (the first at its phase, so the window holds all or all but one).
  CHECK(count["ETC1"] >= 1999);
  CHECK(count["ETC1"] <= 2000);
  CHECK(count["EBC1"] == 200);
  CHECK(count["EBC2"] == 200);
  CHECK(count["CVW"] == 20);
}

}  // namespace wb
