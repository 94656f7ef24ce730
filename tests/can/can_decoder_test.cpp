#include "can/can_decoder.hpp"

#include <catch2/catch.hpp>

#include <cmath>

#include "bus_test_support.hpp"
#include "can/can_bus.hpp"
#include "can/message_catalog.hpp"
#include "core/units.hpp"

namespace wb {
namespace {

constexpr double kReferenceTorqueNm = 2000.0;
constexpr std::uint64_t kSeed = 11;


// Half of each signal's resolution, in SI.
double half_step_si(SignalId id) {
  const SignalSpec* s = test::truck_catalog().signal(id);
  return s ? 0.5 * s->factor * s->to_si : 0.0;
}

TEST_CASE("bus then decoder gives back the truth within quantisation", "[can][decoder]") {
  TruthSample truth;
  truth.speed_mps = 15.3;
  truth.wheel_speed_radps = 15.3 / test::kWheelRadiusM;
  truth.engine_speed_radps = 1234.0 * kRpmToRadPerS;
  truth.engine_torque_nm = 523.0;
  truth.engine_friction_torque_nm = 81.0;
  truth.accelerator_pedal = 0.613;
  truth.gear = 7;
  truth.brake_applied = true;
  truth.clutch_depressed = false;
  TruthSample later = truth;
  later.t_s = 1.0;

  CanBus bus = test::truck_bus(test::truck_bus_options(), test::noise_free(), kReferenceTorqueNm, kSeed);
  std::vector<CanFrame> frames;
  bus.emit(truth, later, frames);
  CanDecoder decoder(test::truck_catalog());
  SignalSnapshot snapshot;
  for (const CanFrame& f : frames) decoder.decode(f, snapshot);
  CHECK(decoder.unknown_frames() == 0);

  const struct {
    SignalId id;
    double expected;
  } cases[] = {
      {SignalId::kWheelSpeed, 15.3},
      {SignalId::kEngineSpeed, 1234.0 * kRpmToRadPerS},
      {SignalId::kActualEngineTorque, (523.0 + 81.0) / kReferenceTorqueNm},
      {SignalId::kNominalFrictionTorque, 81.0 / kReferenceTorqueNm},
      {SignalId::kAcceleratorPedal, 0.613},
      {SignalId::kBrakeSwitch, 1.0},
      {SignalId::kClutchSwitch, 0.0},
      {SignalId::kCurrentGear, 7.0},
  };
  for (const auto& c : cases) {
    INFO(signal_name(c.id));
    const SignalValue& v = snapshot.get(c.id);
    CHECK(v.count > 0);
    CHECK(v.t_s > 0.0);
    CHECK(v.t_s <= 1.0);
    CHECK(std::abs(v.value - c.expected) <= half_step_si(c.id) * (1.0 + 1e-9));
  }
  CHECK(snapshot.get(SignalId::kEngineSpeed).count == 50);  // 20 ms over 1 s
}

TEST_CASE("the shuttle's 11-bit frames decode with their signed fields", "[can][decoder]") {
  const MessageCatalog& shuttle = message_catalog("shuttle_ev");
  CanDecoder decoder(shuttle);
  SignalSnapshot snapshot;
  CanFrame inv;
  inv.t_s = 1.25;
  inv.id = 0x110;
  inv.extended = false;
  inv.data = {0x18, 0xFC, 0x10, 0x27, 0, 0, 0, 0};  // torque 0xFC18 = −1000 → −100 N·m, speed 0x2710 = 10000 rpm
  decoder.decode(inv, snapshot);
  CHECK(snapshot.value(SignalId::kMotorTorque) == Approx(-100.0));
  CHECK(snapshot.value(SignalId::kEngineSpeed) == Approx(10000.0 * kRpmToRadPerS));
  CHECK(decoder.unknown_frames() == 0);
  inv.extended = true;  // the same id as a 29-bit frame is another frame
  decoder.decode(inv, snapshot);
  CHECK(decoder.unknown_frames() == 1);
}

TEST_CASE("decoder ignores the source address and counts unknown frames", "[can][decoder]") {
  CanDecoder decoder(test::truck_catalog());
  SignalSnapshot snapshot;
  CanFrame ccvs;
  ccvs.t_s = 2.5;
  ccvs.id = 0x18FEF131;  // CCVS1 from SA 0x31, as a second node sends it on real trucks
  ccvs.data = {0xFF, 0x00, 0x14, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF};  // 20 km/h, switches n/a
  decoder.decode(ccvs, snapshot);
  CHECK(snapshot.value(SignalId::kWheelSpeed) == Approx(20.0 * kKmhToMps));
  CHECK(snapshot.get(SignalId::kWheelSpeed).t_s == 2.5);
  CHECK(std::isnan(snapshot.value(SignalId::kBrakeSwitch)));  // 11 = not available
  CHECK(snapshot.get(SignalId::kBrakeSwitch).count == 1);

  CanFrame ebc1 = ccvs;
  ebc1.id = 0x18F0010B;  // EBC1: not in the catalog
  decoder.decode(ebc1, snapshot);
  CanFrame standard = ccvs;
  standard.extended = false;
  standard.id = 0x0F1;
  decoder.decode(standard, snapshot);
  CHECK(decoder.unknown_frames() == 2);
  CHECK(snapshot.get(SignalId::kWheelSpeed).count == 1);
}

TEST_CASE("error codes decode as NaN, short frames leave missing signals", "[can][decoder]") {
  CanDecoder decoder(test::truck_catalog());
  SignalSnapshot snapshot;
  CanFrame eec1;
  eec1.id = 0x0CF00400;
  eec1.data = {0xFF, 0xFF, 0xFE, 0x00, 0xFE, 0xFF, 0xFF, 0xFF};  // torque error, speed 0xFE00 error
  decoder.decode(eec1, snapshot);
  CHECK(std::isnan(snapshot.value(SignalId::kActualEngineTorque)));
  CHECK(std::isnan(snapshot.value(SignalId::kEngineSpeed)));

  eec1.dlc = 4;  // engine speed's second byte is missing
  eec1.data = {0xFF, 0xFF, 0x7D, 0x10, 0, 0, 0, 0};
  decoder.decode(eec1, snapshot);
  CHECK(snapshot.value(SignalId::kActualEngineTorque) == 0.0);  // 0x7D = 125 → 0 %
  CHECK(snapshot.get(SignalId::kEngineSpeed).count == 1);
}

}  // namespace
}  // namespace wb
