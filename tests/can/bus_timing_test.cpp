// The wire: frame lengths, arbitration delays, bus load; bursts of lost frames, silent nodes and
// bus-off periods. Statistical checks are held to 4 standard errors of their estimate, and that
// bound is itself checked to lie inside 10 % of the setting (so the test could tell a 10 % error).

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <vector>

#include "can/can_frame_timing.hpp"
#include "tests/can/bus_test_support.hpp"

namespace wb {
namespace {

constexpr std::uint64_t kSeed = 11;
constexpr double kReferenceTorqueNm = 700.0;
constexpr double kTickS = 0.01;

TEST_CASE("frame lengths: 128 bits for 8 bytes extended, stuff bits by model", "[can][timing]") {
  CanFrame ext;
  ext.id = 0x18FEF100;
  ext.data.fill(0xFF);
  CHECK(frame_bits(ext, StuffingModel::kNone) == 128);
  CHECK(frame_bits(ext, StuffingModel::kWorstCase) == 128 + 29);  // ⌊(54 + 64 − 1)/4⌋
  CanFrame std_frame;
  std_frame.extended = false;
  std_frame.id = 0x110;
  CHECK(frame_bits(std_frame, StuffingModel::kNone) == 108);
  CHECK(frame_bits(std_frame, StuffingModel::kWorstCase) == 132);  // 135 with the intermission, the textbook figure
  // Hand count: a standard frame of id 0 and no data is 19 dominant bits and a CRC of 0 (15 more),
  // 34 equal bits: a stuff bit after every 5, 6 in all.
  CanFrame zero;
  zero.extended = false;
  zero.id = 0;
  zero.dlc = 0;
  zero.data.fill(0);
  CHECK(frame_bits(zero, StuffingModel::kExact) == 44 + 6);
  // Exact counts lie between the bounds for any frame.
  RandomStream random(kSeed, "test.frames");
  for (int i = 0; i < 1000; ++i) {
    CanFrame f;
    f.id = static_cast<std::uint32_t>(random.next_u64() & 0x1FFFFFFF);
    for (auto& b : f.data) b = static_cast<std::uint8_t>(random.next_u64());
    const int exact = frame_bits(f, StuffingModel::kExact);
    REQUIRE(exact >= 128);
    REQUIRE(exact <= 157);
  }
}

// Every single-frame truck message at 0.1 s, all due together at 0.05 + k·0.1 s; EC1 kept away.
BusOptions burst_every_100ms(double bit_rate_bps) {
  BusOptions options = test::truck_bus_options();
  for (std::size_t m = 0; m < options.messages.size(); ++m) {
    if (test::truck_catalog().messages()[m].multi_packet()) {
      options.messages[m].phase_s = 0.0123;  // its packets at 0.0123 + j·0.05 s, never near x.x5 s
    } else {
      options.messages[m] = MessageTiming{0.1, 0.05, 0.0, 0.0};
    }
  }
  options.arbitration = true;
  options.stuffing = StuffingModel::kWorstCase;  // every 8-byte frame 157 bits, 160 with the intermission
  options.bit_rate_bps = bit_rate_bps;
  return options;
}

TEST_CASE("frames due together go out lowest identifier first, each delayed exactly by those before it", "[can][timing]") {
  for (double rate : {250000.0, 500000.0}) {
    INFO("bit rate " << rate);
    const double bit_s = 1.0 / rate;
    CanBus bus = test::truck_bus(burst_every_100ms(rate), test::noise_free(), kReferenceTorqueNm, kSeed);
    const auto frames = test::run_bus(bus, /* duration_s = */ 20.0, kTickS);
    std::vector<std::uint32_t> ids;
    for (const MessageSpec& m : test::truck_catalog().messages()) {
      if (!m.multi_packet()) ids.push_back(m.can_id);
    }
    std::sort(ids.begin(), ids.end());  // the order they win arbitration in
    std::size_t checked = 0;
    double total_delay = 0.0;
    for (const CanFrame& f : frames) {
      const auto rank = std::find(ids.begin(), ids.end(), f.id);
      if (rank == ids.end()) continue;  // EC1's transport frames
      const double due = 0.05 + 0.1 * std::floor((f.t_s - 0.05) / 0.1);
      const double r = static_cast<double>(rank - ids.begin());
      // end of frame = due + its own 157 bits + 160 bits for each frame that won before it
      CHECK(f.t_s - due == Approx((157.0 + 160.0 * r) * bit_s).margin(1e-9));
      total_delay += f.t_s - due;
      ++checked;
    }
    CHECK(checked == 200 * ids.size());
    // Closed form of the mean queueing delay of n frames due together: 157 b + 160 b·(n − 1)/2.
    const double n = static_cast<double>(ids.size());
    CHECK(total_delay / static_cast<double>(checked) == Approx((157.0 + 160.0 * (n - 1.0) / 2.0) * bit_s).epsilon(1e-9));
  }
}

TEST_CASE("with arbitration, frames do not depend on the tick length either", "[can][timing]") {
  BusOptions options = burst_every_100ms(250000.0);
  options.stuffing = StuffingModel::kExact;
  for (MessageTiming& t : options.messages) t.jitter_s = 0.01 * t.period_s;
  CanBus coarse = test::truck_bus(options, SensorOptions{}, kReferenceTorqueNm, kSeed);
  CanBus fine = test::truck_bus(options, SensorOptions{}, kReferenceTorqueNm, kSeed);
  const auto fc = test::run_bus(coarse, /* duration_s = */ 6.0, /* tick_s = */ 0.01);
  const auto ff = test::run_bus(fine, /* duration_s = */ 6.0, /* tick_s = */ 0.0003);
  REQUIRE(fc.size() == ff.size());
  for (std::size_t i = 0; i < fc.size(); ++i) {
    CHECK(fc[i].t_s == ff[i].t_s);
    CHECK(fc[i].id == ff[i].id);
    if (i > 0) CHECK(fc[i].t_s > fc[i - 1].t_s);  // one frame on the wire at a time
  }
}

TEST_CASE("the measured bus load is the computed one", "[can][timing]") {
  constexpr double kDurationS = 100.0;
  for (StuffingModel stuffing : {StuffingModel::kWorstCase, StuffingModel::kNone}) {
    BusOptions options = test::truck_bus_options();
    options.stuffing = stuffing;
    options.arbitration = true;  // the wire's time is modelled only then
    CanBus bus = test::truck_bus(options, test::noise_free(), kReferenceTorqueNm, kSeed);
    test::run_bus(bus, kDurationS, kTickS);
    const double bits = stuffing == StuffingModel::kWorstCase ? 157.0 + 3.0 : 128.0 + 3.0;
    double computed = 0.0;  // Σ frames per second × bits per frame / bit rate
    for (std::size_t m = 0; m < test::truck_catalog().messages().size(); ++m) {
      computed += test::frames_per_message(m) / options.messages[m].period_s * bits / options.bit_rate_bps;
    }
    // Deterministic: the only difference is the frames a 100 s window cuts at its ends (< 1 per message).
    CHECK(bus.bus_load() == Approx(computed).epsilon(0.01));
    CHECK(std::abs(bus.bus_load() - computed) < 0.1 * computed);
  }
  // The truck's default bus at 250 kbit/s: about 216 frames a second (half of them ETC1's), some
  // 12 % of the wire.
  BusOptions wire = test::truck_bus_options();
  wire.arbitration = true;
  CanBus exact = test::truck_bus(wire, test::noise_free(), kReferenceTorqueNm, kSeed);
  test::run_bus(exact, kDurationS, kTickS);
  CHECK(exact.bus_load() > 0.10);
  CHECK(exact.bus_load() < 0.14);
}

TEST_CASE("burst losses: the loss rate and the mean burst length match the Gilbert model's", "[can][faults]") {
  constexpr double kEnter = 0.02, kExit = 0.25;  // loss rate 0.0741, mean burst 4 frames
  BusOptions options = test::truck_bus_options();
  options.burst_loss = BurstLoss{kEnter, kExit};
  CanBus bus = test::truck_bus(options, test::noise_free(), kReferenceTorqueNm, kSeed);
  const auto frames = test::run_bus(bus, /* duration_s = */ 2000.0, /* tick_s = */ 0.05);
  const double n = static_cast<double>(bus.wire_frames());
  CHECK(static_cast<double>(frames.size() + bus.burst_lost_frames()) == n);
  const double pi = options.burst_loss.loss_rate();
  // The loss indicator is a two-state Markov chain with eigenvalue λ = 1 − enter − exit: the mean
  // of n correlated draws has variance π(1 − π)/n · (1 + λ)/(1 − λ).
  const double lambda = 1.0 - kEnter - kExit;
  const double rate_se = std::sqrt(pi * (1.0 - pi) / n * (1.0 + lambda) / (1.0 - lambda));
  const double rate = static_cast<double>(bus.burst_lost_frames()) / n;
  CHECK(std::abs(rate - pi) < 4.0 * rate_se);
  CHECK(4.0 * rate_se < 0.1 * pi);
  // Burst lengths are geometric with mean 1/exit and standard deviation sqrt(1 − exit)/exit.
  const double bursts = static_cast<double>(bus.bursts());
  const double mean_burst = static_cast<double>(bus.burst_lost_frames()) / bursts;
  const double burst_se = std::sqrt(1.0 - kExit) / kExit / std::sqrt(bursts);
  CHECK(std::abs(mean_burst - options.burst_loss.mean_burst_frames()) < 4.0 * burst_se);
  CHECK(4.0 * burst_se < 0.1 * options.burst_loss.mean_burst_frames());
}

TEST_CASE("a silent node's frames are absent exactly in its interval, or for good", "[can][faults]") {
  BusOptions options = test::truck_bus_options();
  options.node_faults.push_back({NodeFault::Kind::kSilentNode, "Transmission", 3.0, 7.0});
  options.node_faults.push_back({NodeFault::Kind::kSilentNode, "Engine", 10.0});
  CanBus bus = test::truck_bus(options, test::noise_free(), kReferenceTorqueNm, kSeed);
  const auto frames = test::run_bus(bus, /* duration_s = */ 15.0, kTickS);
  const std::size_t etc2 = test::message_index("etc2");
  const MessageTiming& t = options.messages[etc2];
  std::vector<double> etc2_times;
  std::size_t engine_after = 0, engine_before = 0;
  for (const CanFrame& f : frames) {
    const std::size_t m = test::message_of(f);
    if (m == etc2) etc2_times.push_back(f.t_s);
    if (test::truck_catalog().messages()[m].transmitter == "Engine") (f.t_s >= 10.0 ? engine_after : engine_before)++;
  }
  // ETC2 due at k·0.1 + phase: every one outside [3, 7), none inside.
  std::size_t expected = 0;
  for (int k = 0; k * t.period_s + t.phase_s <= 15.0; ++k) {
    const double due = k * t.period_s + t.phase_s;
    if (due < 3.0 || due >= 7.0) ++expected;
  }
  CHECK(etc2_times.size() == expected);
  for (double x : etc2_times) CHECK((x < 3.0 || x >= 7.0));
  CHECK(engine_after == 0);
  CHECK(engine_before > 0);
  CHECK(bus.silenced_frames() > 0);
}

TEST_CASE("bus-off: the node's queue is discarded, it sends nothing for the period, then recovers", "[can][faults]") {
  const double bit_s = 1.0 / 250000.0;
  BusOptions options = burst_every_100ms(250000.0);
  // Bus-off during the second frame of the burst at 0.05 s: ETC1 has gone, EEC2 is on the wire.
  const double start = 0.05 + 240.0 * bit_s;
  options.node_faults.push_back({NodeFault::Kind::kBusOff, "Engine", start, 1.0});
  CanBus bus = test::truck_bus(options, test::noise_free(), kReferenceTorqueNm, kSeed);
  const auto frames = test::run_bus(bus, /* duration_s = */ 2.0, kTickS);
  std::vector<std::string> first_burst;
  std::size_t engine_inside = 0, engine_after = 0;
  for (const CanFrame& f : frames) {
    const MessageSpec& m = test::truck_catalog().messages()[test::message_of(f)];
    if (f.t_s > 0.05 && f.t_s < 0.06) first_burst.push_back(m.name);
    // (EEC2, on the wire when the controller went bus-off, ends its frame: ISO 11898-1 counts errors
    // per frame; it is the first burst's and checked above.)
    if (m.transmitter == "Engine" && f.t_s > 0.06) (f.t_s < 1.0 ? engine_inside : engine_after)++;
  }
  // EEC1, EEC3 and CCVS1 were queued: gone; the transmission's and the brakes' go on.
  CHECK(first_burst == std::vector<std::string>{"ETC1", "EEC2", "EBC1", "ETC2", "CVW", "EBC2"});
  CHECK(engine_inside == 0);
  CHECK(engine_after > 0);  // it recovered: its frames from 1.0 s on
  CHECK(bus.silenced_frames() >= 2);
}

TEST_CASE("invalid wire and fault options are refused with their key", "[can][timing]") {
  BusOptions options = test::truck_bus_options();
  options.bit_rate_bps = 300000.0;
  CHECK_THROWS_WITH(options.validate(test::truck_catalog()), Catch::Contains("bus.bit_rate_bps = 300000"));
  options = test::truck_bus_options();
  options.node_faults.push_back({NodeFault::Kind::kSilentNode, "Radio", 1.0});
  CHECK_THROWS_WITH(options.validate(test::truck_catalog()), Catch::Contains("'Radio' sends nothing"));
  options = test::truck_bus_options();
  options.node_faults.push_back({NodeFault::Kind::kBusOff, "Engine", 2.0, 1.0});
  CHECK_THROWS_WITH(options.validate(test::truck_catalog()), Catch::Contains("must end after it starts"));
  options = test::truck_bus_options();
  options.messages[test::message_index("ec1")].packet_interval_s = 0.3;
  CHECK_THROWS_WITH(options.validate(test::truck_catalog()), Catch::Contains("bus.ec1.packet_interval_s"));
}

}  // namespace
}  // namespace wb

namespace wb {
namespace {

// The definition, one bit at a time: the region's bits, its CRC-15 by can_crc15, and a stuff bit
// after every five equal bits, itself the first of the next run.
int reference_stuff_bits(const CanFrame& f) {
  std::vector<std::uint8_t> bits;
  const auto put = [&](std::uint32_t value, int count) {
    for (int i = count - 1; i >= 0; --i) bits.push_back(static_cast<std::uint8_t>(value >> i & 1u));
  };
  put(0, 1);
  if (f.extended) {
    put(f.id >> 18, 11);
    put(3, 2);
    put(f.id & 0x3FFFF, 18);
    put(0, 3);
  } else {
    put(f.id, 11);
    put(0, 3);
  }
  put(f.dlc, 4);
  for (int i = 0; i < f.dlc; ++i) put(f.data[i], 8);
  put(can_crc15(bits.data(), static_cast<int>(bits.size())), 15);
  int stuff = 0, run = 1;
  std::uint8_t last = bits[0];
  for (std::size_t i = 1; i < bits.size(); ++i) {
    if (bits[i] != last) {
      last = bits[i];
      run = 1;
    } else if (++run == 5) {
      ++stuff;
      last = static_cast<std::uint8_t>(1u - last);
      run = 1;
    }
  }
  return stuff;
}

TEST_CASE("the exact stuff bits, counted run by run, are the bitwise definition's for any frame", "[can][timing]") {
  std::mt19937_64 random(7);
  for (int k = 0; k < 20000; ++k) {
    CanFrame f;
    f.extended = k % 3 != 0;
    f.id = static_cast<std::uint32_t>(random()) & (f.extended ? 0x1FFFFFFFu : 0x7FFu);
    f.dlc = static_cast<std::uint8_t>(random() % 9);
    for (auto& b : f.data) b = k % 4 == 0 ? 0xFF : k % 4 == 1 ? 0x00 : static_cast<std::uint8_t>(random());
    const int unstuffed = frame_bits(f, StuffingModel::kNone);
    INFO(k);
    REQUIRE(frame_bits(f, StuffingModel::kExact) == unstuffed + reference_stuff_bits(f));
  }
}

}  // namespace
}  // namespace wb
