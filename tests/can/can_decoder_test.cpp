#include "can/can_decoder.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <string>
#include <utility>
#include <vector>

#include "bus_test_support.hpp"
#include "can/can_bus.hpp"
#include "can/j1939_codec.hpp"
#include "can/message_catalog.hpp"
#include "core/error.hpp"
#include "core/units.hpp"

namespace wb {
namespace {

constexpr double kReferenceTorqueNm = 2000.0;
constexpr std::uint64_t kSeed = 11;


// Half of each signal's resolution, in SI.
double half_step_si(SignalName id) {
  const SignalSpec* s = test::truck_catalog().feeding(id);
  return s ? 0.5 * s->factor * s->to_si : 0.0;
}

// A frame of the truck catalog's message `key` from source address sa, every byte 0xFF (every
// field not available) but the raw fields given.
CanFrame truck_frame(const std::string& key, std::uint8_t sa, double t_s,
                     std::initializer_list<std::pair<SignalName, std::uint64_t>> raws = {}) {
  const MessageSpec& message = test::truck_catalog().messages()[test::message_index(key)];
  CanFrame frame;
  frame.t_s = t_s;
  frame.id = (message.can_id & ~std::uint32_t{0xFF}) | sa;
  frame.data.fill(0xFF);
  for (const auto& [id, raw] : raws) {
    const SignalSpec* s = test::truck_catalog().feeding(id);
    pack_bits(frame.data, s->start_bit, s->bit_length, raw);
  }
  return frame;
}

// Raw code of `id` for a physical value in the catalog's unit.
std::uint64_t raw_of(SignalName id, double physical) { return encode_raw(*test::truck_catalog().feeding(id), physical); }
std::uint64_t error_of(SignalName id) { return raw_error(test::truck_catalog().feeding(id)->bit_length); }

// Same value, NaN equal to NaN.
bool same(double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; }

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
  test::NamedSnapshot snapshot;
  for (const CanFrame& f : frames) decoder.decode(f, snapshot);
  CHECK(decoder.unknown_frames() == 0);

  const struct {
    SignalName id;
    double expected;
  } cases[] = {
      {bus_signal::kWheelSpeed, 15.3},
      {bus_signal::kEngineSpeed, 1234.0 * kRpmToRadPerS},
      {bus_signal::kActualEngineTorque, (523.0 + 81.0) / kReferenceTorqueNm},
      {bus_signal::kNominalFrictionTorque, 81.0 / kReferenceTorqueNm},
      {bus_signal::kAcceleratorPedal, 0.613},
      {bus_signal::kBrakeSwitch, 1.0},
      {bus_signal::kClutchSwitch, 0.0},
      {bus_signal::kCurrentGear, 7.0},
  };
  for (const auto& c : cases) {
    INFO(c.id.name);
    const SignalValue& v = snapshot.get(c.id);
    CHECK(v.count > 0);
    CHECK(v.t_s > 0.0);
    CHECK(v.t_s <= 1.0);
    CHECK(std::abs(v.value - c.expected) <= half_step_si(c.id) * (1.0 + 1e-9));
  }
  CHECK(snapshot.get(bus_signal::kEngineSpeed).count == 50);  // 20 ms over 1 s
}

TEST_CASE("the shuttle's 11-bit frames decode with their signed fields", "[can][decoder]") {
  const MessageCatalog& shuttle = message_catalog("shuttle_ev");
  CanDecoder decoder(shuttle);
  test::NamedSnapshot snapshot(shuttle);
  CanFrame inv;
  inv.t_s = 1.25;
  inv.id = 0x110;
  inv.extended = false;
  inv.data = {0x18, 0xFC, 0x10, 0x27, 0, 0, 0, 0};  // torque 0xFC18 = −1000 → −100 N·m, speed 0x2710 = 10000 rpm
  decoder.decode(inv, snapshot);
  CHECK(snapshot.value(bus_signal::kMotorTorque) == Approx(-100.0));
  CHECK(snapshot.value(bus_signal::kEngineSpeed) == Approx(10000.0 * kRpmToRadPerS));
  CHECK(decoder.unknown_frames() == 0);
  inv.extended = true;  // the same id as a 29-bit frame is another frame
  decoder.decode(inv, snapshot);
  CHECK(decoder.unknown_frames() == 1);
}

TEST_CASE("a catalog PGN from another source address is taken only when the options say so", "[can][decoder][sa]") {
  CanFrame ccvs;
  ccvs.t_s = 2.5;
  ccvs.id = 0x18FEF131;  // CCVS1 from SA 0x31, as a second node sends it on real trucks
  ccvs.data = {0xFF, 0x00, 0x14, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF};  // 20 km/h, switches n/a
  CanFrame erc1 = ccvs;
  erc1.id = 0x18F00010;  // ERC1 (the retarder's): not in the catalog
  CanFrame standard = ccvs;
  standard.extended = false;
  standard.id = 0x0F1;

  SECTION("by default only the catalog's sender (0x00) feeds CCVS1: ignored, counted apart from unknown ids") {
    CanDecoder decoder(test::truck_catalog());
    test::NamedSnapshot snapshot;
    decoder.decode(ccvs, snapshot);
    decoder.decode(erc1, snapshot);
    decoder.decode(standard, snapshot);
    CHECK(decoder.unknown_frames() == 2);
    CHECK(decoder.other_source_frames() == 1);
    CHECK(decoder.ignored_values(test::truck_index(bus_signal::kWheelSpeed)) == 1);
    CHECK(decoder.ignored_values(test::truck_index(bus_signal::kBrakeSwitch)) == 1);
    CHECK(snapshot.get(bus_signal::kWheelSpeed).count == 0);
    CHECK(snapshot.get(bus_signal::kBrakeSwitch).count == 0);
  }
  SECTION("with any sender it is taken, and its not-available switches too, as no valid value came before") {
    CanDecoder decoder(test::truck_catalog(), DecoderOptions::every_signal(DecoderOptions::kAnySender));
    test::NamedSnapshot snapshot;
    decoder.decode(ccvs, snapshot);
    decoder.decode(erc1, snapshot);
    decoder.decode(standard, snapshot);
    CHECK(snapshot.value(bus_signal::kWheelSpeed) == Approx(20.0 * kKmhToMps));
    CHECK(snapshot.get(bus_signal::kWheelSpeed).t_s == 2.5);
    CHECK(decoder.current_source(test::truck_index(bus_signal::kWheelSpeed)) == 0x31);
    CHECK(std::isnan(snapshot.value(bus_signal::kBrakeSwitch)));  // 11 = not available
    CHECK(snapshot.get(bus_signal::kBrakeSwitch).count == 1);
    CHECK(decoder.current_source(test::truck_index(bus_signal::kBrakeSwitch)) == -1);
    CHECK(decoder.unknown_frames() == 2);
    CHECK(decoder.other_source_frames() == 0);
    CHECK(snapshot.get(bus_signal::kWheelSpeed).count == 1);
  }
  SECTION("a fixed SA for one signal leaves the message's other signals on the catalog's sender") {
    DecoderOptions options;
    options.set(bus_signal::kWheelSpeed, 0x31);
    CanDecoder decoder(test::truck_catalog(), options);
    test::NamedSnapshot snapshot;
    decoder.decode(ccvs, snapshot);
    CHECK(snapshot.value(bus_signal::kWheelSpeed) == Approx(20.0 * kKmhToMps));
    CHECK(snapshot.get(bus_signal::kBrakeSwitch).count == 0);
    CHECK(decoder.ignored_values(test::truck_index(bus_signal::kBrakeSwitch)) == 1);
    CHECK(decoder.other_source_frames() == 0);  // the frame fed one signal
    CanFrame from_engine = ccvs;
    from_engine.id = 0x18FEF100;
    decoder.decode(from_engine, snapshot);  // the engine's speed is now the other sender's
    CHECK(decoder.ignored_values(test::truck_index(bus_signal::kWheelSpeed)) == 1);
    CHECK(snapshot.get(bus_signal::kWheelSpeed).count == 1);
    CHECK(snapshot.get(bus_signal::kBrakeSwitch).count == 1);
  }
}

TEST_CASE("error codes decode as NaN, short frames leave missing signals", "[can][decoder]") {
  CanDecoder decoder(test::truck_catalog());
  test::NamedSnapshot snapshot;
  CanFrame eec1;
  eec1.id = 0x0CF00400;
  eec1.data = {0xFF, 0xFF, 0xFE, 0x00, 0xFE, 0xFF, 0xFF, 0xFF};  // torque error, speed 0xFE00 error
  decoder.decode(eec1, snapshot);
  CHECK(std::isnan(snapshot.value(bus_signal::kActualEngineTorque)));
  CHECK(std::isnan(snapshot.value(bus_signal::kEngineSpeed)));

  eec1.dlc = 4;  // engine speed's second byte is missing
  eec1.data = {0xFF, 0xFF, 0x7D, 0x10, 0, 0, 0, 0};
  decoder.decode(eec1, snapshot);
  CHECK(snapshot.value(bus_signal::kActualEngineTorque) == 0.0);  // 0x7D = 125 → 0 %
  CHECK(snapshot.get(bus_signal::kEngineSpeed).count == 1);
}

// The case: CCVS1 and EEC2 from two senders, one with valid values, the other with every
// field not available (or, one frame in three, in error), at its own period and phase so that the
// two streams interleave. At every frame of the merged stream the decoded signals must be those of
// a decoder that sees only the valid sender's frames.
struct TwoSenders {
  std::uint8_t valid_sa;      // SA of the valid CCVS1 and EEC2
  std::uint8_t invalid_sa;    // SA of the not-available ones
  DecoderOptions options;
};

struct TwoSenderResult {
  std::size_t frames_checked = 0;  // merged frames after which a valid value had been received
  std::size_t mismatches = 0;      // signals that differ from the valid-only decoder
  std::size_t nan_after_valid = 0; // signals NaN although a valid value had been received
  std::uint64_t other_source_frames = 0;
  std::size_t invalid_frames = 0;  // not-available/error frames in the merged stream
};

TwoSenderResult run_two_senders(const TwoSenders& setup) {
  constexpr double kDurationS = 20.0;
  constexpr double kTickS = 0.01;
  CanBus bus = test::truck_bus(test::truck_bus_options(), SensorOptions{}, kReferenceTorqueNm, kSeed);
  std::vector<CanFrame> valid = test::run_bus(bus, kDurationS, kTickS);
  const std::size_t ccvs1 = test::message_index("ccvs1");
  const std::size_t eec2 = test::message_index("eec2");
  for (CanFrame& f : valid) {
    const std::size_t m = test::message_of(f);
    if (m == ccvs1 || m == eec2) f.id = (f.id & ~std::uint32_t{0xFF}) | setup.valid_sa;
  }
  // The merged stream, each frame marked as the valid sender's or not.
  std::vector<std::pair<CanFrame, bool>> merged;
  for (const CanFrame& f : valid) merged.emplace_back(f, true);
  TwoSenderResult result;
  const struct {
    const char* key;
    double period_s;
    double phase_s;
  } invalid_streams[] = {{"ccvs1", 0.1, 0.005}, {"eec2", 0.05, 0.003}};  // first before the valid ones
  for (const auto& stream : invalid_streams) {
    const bool eec2_stream = std::string(stream.key) == "eec2";
    for (int k = 0; stream.phase_s + k * stream.period_s < kDurationS; ++k) {
      const double t_s = stream.phase_s + k * stream.period_s;
      CanFrame f = truck_frame(stream.key, setup.invalid_sa, t_s);  // every field not available
      if (k % 3 == 2 && eec2_stream) {  // one in three: error codes instead
        f = truck_frame(stream.key, setup.invalid_sa, t_s,
                        {{bus_signal::kAcceleratorPedal, error_of(bus_signal::kAcceleratorPedal)}});
      } else if (k % 3 == 2) {
        f = truck_frame(stream.key, setup.invalid_sa, t_s,
                        {{bus_signal::kWheelSpeed, error_of(bus_signal::kWheelSpeed)},
                         {bus_signal::kBrakeSwitch, error_of(bus_signal::kBrakeSwitch)},
                         {bus_signal::kClutchSwitch, error_of(bus_signal::kClutchSwitch)}});
      }
      merged.emplace_back(f, false);
      ++result.invalid_frames;
    }
  }
  std::stable_sort(merged.begin(), merged.end(),
                   [](const auto& a, const auto& b) { return a.first.t_s < b.first.t_s; });

  CanDecoder reference(test::truck_catalog(), setup.options);  // sees only the valid sender's frames
  CanDecoder decoder(test::truck_catalog(), setup.options);
  test::NamedSnapshot expected;
  test::NamedSnapshot snapshot;
  const SignalName checked[] = {bus_signal::kWheelSpeed, bus_signal::kBrakeSwitch, bus_signal::kClutchSwitch,
                              bus_signal::kAcceleratorPedal};
  for (const auto& [f, from_valid_sender] : merged) {
    if (from_valid_sender) reference.decode(f, expected);
    decoder.decode(f, snapshot);
    bool any_valid = false;
    for (SignalName id : checked) {
      if (expected.get(id).count == 0) continue;
      any_valid = true;
      if (!same(snapshot.value(id), expected.value(id)) || snapshot.get(id).t_s != expected.get(id).t_s) ++result.mismatches;
      if (std::isnan(snapshot.value(id))) ++result.nan_after_valid;
    }
    if (any_valid) ++result.frames_checked;
  }
  result.other_source_frames = decoder.other_source_frames();
  return result;
}

TEST_CASE("two senders of CCVS1 and EEC2, one valid and one not available: the valid values hold at every frame",
          "[can][decoder][sa]") {
  SECTION("the engine sends values, another node not-available: the default takes the engine's") {
    const TwoSenderResult r = run_two_senders({0x00, 0x17, DecoderOptions{}});
    CHECK(r.frames_checked > 1000);
    CHECK(r.mismatches == 0);
    CHECK(r.nan_after_valid == 0);
    CHECK(r.other_source_frames == r.invalid_frames);  // every not-available frame ignored and counted
  }
  SECTION("the same with any sender") {
    const TwoSenderResult r = run_two_senders({0x00, 0x17, DecoderOptions::every_signal(DecoderOptions::kAnySender)});
    CHECK(r.frames_checked > 1000);
    CHECK(r.mismatches == 0);
    CHECK(r.nan_after_valid == 0);
    // The invalid sender's first CCVS1 and EEC2 came before any valid value and were stored as NaN.
    CHECK(r.other_source_frames == r.invalid_frames - 2);
  }
  SECTION("another node sends the values, the engine not-available: any sender, or that node's SA, takes them") {
    const DecoderOptions pinned = DecoderOptions{}
                                      .set(bus_signal::kWheelSpeed, 0x17)
                                      .set(bus_signal::kBrakeSwitch, 0x17)
                                      .set(bus_signal::kClutchSwitch, 0x17)
                                      .set(bus_signal::kAcceleratorPedal, 0x17);
    for (const DecoderOptions& options : {pinned, DecoderOptions::every_signal(DecoderOptions::kAnySender)}) {
      const TwoSenderResult r = run_two_senders({0x17, 0x00, options});
      CHECK(r.frames_checked > 1000);
      CHECK(r.mismatches == 0);
      CHECK(r.nan_after_valid == 0);
    }
  }
  SECTION("control: with the default, the engine's own not-available is reported, as J1939 says") {
    const TwoSenderResult r = run_two_senders({0x17, 0x00, DecoderOptions{}});
    CHECK(r.frames_checked == 0);  // the reference (same options) never stores the other node's values
    CanDecoder decoder(test::truck_catalog());
    test::NamedSnapshot snapshot;
    decoder.decode(truck_frame("ccvs1", 0x17, 1.0, {{bus_signal::kWheelSpeed, raw_of(bus_signal::kWheelSpeed, 50.0)}}), snapshot);
    decoder.decode(truck_frame("ccvs1", 0x00, 1.1), snapshot);
    CHECK(std::isnan(snapshot.value(bus_signal::kWheelSpeed)));
    CHECK(snapshot.get(bus_signal::kWheelSpeed).t_s == 1.1);
  }
}

TEST_CASE("any sender: not available never overwrites another sender's valid value, the current source's does",
          "[can][decoder][sa]") {
  CanDecoder decoder(test::truck_catalog(), DecoderOptions{}.set(bus_signal::kWheelSpeed, DecoderOptions::kAnySender));
  test::NamedSnapshot snapshot;
  const SignalName speed = bus_signal::kWheelSpeed;
  const auto speed_frame = [&](std::uint8_t sa, double t_s, std::uint64_t raw) {
    decoder.decode(truck_frame("ccvs1", sa, t_s, {{speed, raw}}), snapshot);
  };
  const std::uint64_t na = raw_not_available(16);
  const SignalValue& v = snapshot.get(speed);

  speed_frame(0x17, 1.0, na);  // nothing valid yet: stored
  CHECK(v.count == 1);
  CHECK(std::isnan(v.value));
  CHECK(decoder.current_source(test::truck_index(speed)) == -1);

  speed_frame(0x00, 1.1, raw_of(speed, 36.0));  // valid from A = 0x00
  CHECK(v.value == Approx(10.0));
  CHECK(decoder.current_source(test::truck_index(speed)) == 0x00);

  speed_frame(0x17, 1.2, na);  // B's not-available: ignored, value and time held
  speed_frame(0x17, 1.25, error_of(speed));  // B's error: ignored too
  CHECK(v.value == Approx(10.0));
  CHECK(v.t_s == 1.1);
  CHECK(v.count == 2);
  CHECK(decoder.ignored_values(test::truck_index(speed)) == 2);

  speed_frame(0x00, 1.3, na);  // A, the current source, says it does not know: NaN
  CHECK(std::isnan(v.value));
  CHECK(v.t_s == 1.3);
  CHECK(decoder.current_source(test::truck_index(speed)) == 0x00);  // still A: it delivered the last valid value

  speed_frame(0x17, 1.4, na);  // B's not-available still ignored
  CHECK(v.t_s == 1.3);
  CHECK(decoder.ignored_values(test::truck_index(speed)) == 3);

  speed_frame(0x17, 1.5, raw_of(speed, 72.0));  // valid from B: taken, B is now the source
  CHECK(v.value == Approx(20.0));
  CHECK(decoder.current_source(test::truck_index(speed)) == 0x17);

  speed_frame(0x00, 1.6, na);  // now A's not-available is the one ignored
  CHECK(v.value == Approx(20.0));
  CHECK(decoder.ignored_values(test::truck_index(speed)) == 4);

  speed_frame(0x17, 1.7, error_of(speed));  // B's error: NaN
  CHECK(std::isnan(v.value));
  CHECK(v.count == 5);

  // The other CCVS1 signals stayed on the catalog's sender (0x00): B's frames never fed them, and a
  // frame counts as other-source only when it fed no signal at all (A's at 1.6 fed the switches).
  CHECK(decoder.ignored_values(test::truck_index(bus_signal::kBrakeSwitch)) == 6);  // B's frames at 1.0, 1.2, 1.25, 1.4, 1.5, 1.7
  CHECK(decoder.other_source_frames() == 3);                     // B's at 1.2, 1.25, 1.4 fed no signal
}

TEST_CASE("a fixed source address ignores every other sender, valid or not", "[can][decoder][sa]") {
  CanDecoder decoder(test::truck_catalog(), DecoderOptions{}.set(bus_signal::kAcceleratorPedal, 0x27));
  test::NamedSnapshot snapshot;
  const SignalName pedal = bus_signal::kAcceleratorPedal;
  decoder.decode(truck_frame("eec2", 0x00, 1.0, {{pedal, raw_of(pedal, 40.0)}}), snapshot);  // the catalog's engine
  CHECK(snapshot.get(pedal).count == 0);
  decoder.decode(truck_frame("eec2", 0x27, 1.1, {{pedal, raw_of(pedal, 20.0)}}), snapshot);
  CHECK(snapshot.value(pedal) == Approx(0.2));
  decoder.decode(truck_frame("eec2", 0x00, 1.2, {{pedal, raw_of(pedal, 40.0)}}), snapshot);
  CHECK(snapshot.value(pedal) == Approx(0.2));
  decoder.decode(truck_frame("eec2", 0x27, 1.3), snapshot);  // the chosen sender: not available
  CHECK(std::isnan(snapshot.value(pedal)));
  CHECK(snapshot.get(pedal).t_s == 1.3);
  CHECK(decoder.ignored_values(test::truck_index(pedal)) == 2);
  CHECK(decoder.other_source_frames() == 2);  // EEC2 carries only the pedal
  CHECK(decoder.unknown_frames() == 0);
}

TEST_CASE("decoder options are checked", "[can][decoder][sa]") {
  CHECK_NOTHROW(CanDecoder(test::truck_catalog(), DecoderOptions{}.set(bus_signal::kWheelSpeed, 253)));
  CHECK_THROWS_AS(CanDecoder(test::truck_catalog(), DecoderOptions{}.set(bus_signal::kWheelSpeed, 254)), InputError);
  CHECK_THROWS_AS(CanDecoder(test::truck_catalog(), DecoderOptions{}.set(bus_signal::kWheelSpeed, -3)), InputError);
  CHECK_THROWS_WITH(DecoderOptions{}.set(bus_signal::kCurrentGear, 300).validate(),
                    Catch::Contains("current_gear") && Catch::Contains("300"));
  const MessageCatalog& shuttle = message_catalog("shuttle_ev");
  CHECK_NOTHROW(CanDecoder(shuttle));
  CHECK_THROWS_AS(CanDecoder(shuttle, DecoderOptions{}.set(bus_signal::kWheelSpeed, 0x10)), InputError);
  CHECK_THROWS_AS(CanDecoder(shuttle, DecoderOptions::every_signal(DecoderOptions::kAnySender)), InputError);
}

}  // namespace
}  // namespace wb
