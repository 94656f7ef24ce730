// The J1939-21 BAM: segmentation byte for byte, and reassembly with lost, repeated and reordered
// packets, two senders at once, and the 750 ms timeout.

#include <catch2/catch.hpp>

#include <cstdint>
#include <vector>

#include "can/can_decoder.hpp"
#include "can/j1939_codec.hpp"
#include "can/j1939_transport.hpp"
#include "can/message_catalog.hpp"

namespace wb {
namespace {

constexpr std::uint32_t kEc1Pgn = 65251;

// A 40-byte EC1 of distinct bytes, its reference torque (bytes 20-21) 1109 N·m.
std::vector<std::uint8_t> ec1_payload() {
  std::vector<std::uint8_t> data(40);
  for (std::size_t i = 0; i < data.size(); ++i) data[i] = static_cast<std::uint8_t>(0x10 + i);
  data[19] = 1109 & 0xFF;
  data[20] = 1109 >> 8;
  return data;
}

// The frames of a BAM from `sa`, packet j at t0 + j·dt.
std::vector<CanFrame> bam_at(std::uint8_t sa, double t0, double dt, const std::vector<std::uint8_t>& data = ec1_payload()) {
  std::vector<CanFrame> frames = bam_frames(kEc1Pgn, sa, data);
  for (std::size_t j = 0; j < frames.size(); ++j) frames[j].t_s = t0 + static_cast<double>(j) * dt;
  return frames;
}

// Feeds frames; returns the messages completed.
std::vector<TransportMessage> feed(BamReassembler& r, const std::vector<CanFrame>& frames) {
  std::vector<TransportMessage> done;
  TransportMessage m;
  for (const CanFrame& f : frames) {
    if (r.accept(f, m) == BamReassembler::Result::kComplete) done.push_back(m);
  }
  return done;
}

TEST_CASE("a BAM is the announcement then ceil(size/7) packets, as J1939-21 lays them out", "[can][transport]") {
  const std::vector<CanFrame> frames = bam_frames(kEc1Pgn, /* source_address = */ 0x00, ec1_payload());
  REQUIRE(frames.size() == 1 + 6);
  // TP.CM_BAM: priority 7, PGN 0xEC00 to the global address 0xFF, from SA 0.
  CHECK(frames[0].id == 0x1CECFF00u);
  CHECK(frames[0].extended);
  CHECK(frames[0].dlc == 8);
  const std::array<std::uint8_t, 8> cm = {32, 40, 0, 6, 0xFF, 0xE3, 0xFE, 0x00};  // size 40, 6 packets, PGN 0x00FEE3
  CHECK(frames[0].data == cm);
  const std::vector<std::uint8_t> data = ec1_payload();
  for (std::size_t j = 1; j <= 6; ++j) {
    INFO("packet " << j);
    CHECK(frames[j].id == 0x1CEBFF00u);
    CHECK(frames[j].data[0] == j);
    for (std::size_t b = 0; b < 7; ++b) {
      const std::size_t i = 7 * (j - 1) + b;
      CHECK(frames[j].data[1 + b] == (i < data.size() ? data[i] : 0xFF));  // the last packet's 2 spare bytes are 0xFF
    }
  }
  CHECK(j1939_tp::packet_count(9) == 2);
  CHECK(j1939_tp::packet_count(1785) == 255);
}

TEST_CASE("a multi-packet EC1 is reassembled byte for byte, stamped with its last packet", "[can][transport]") {
  BamReassembler r;
  const auto done = feed(r, bam_at(0x00, /* t0 = */ 1.0, /* dt = */ 0.05));
  REQUIRE(done.size() == 1);
  CHECK(done[0].pgn == kEc1Pgn);
  CHECK(done[0].source_address == 0x00);
  CHECK(done[0].data == ec1_payload());
  CHECK(done[0].t_s == Approx(1.30));
  CHECK(r.completed() == 1);
  CHECK(r.open_sessions() == 0);
  CHECK(r.aborted() + r.sequence_errors() + r.timeouts() + r.stray_packets() == 0);
}

TEST_CASE("a lost, repeated or reordered packet drops the session and is counted", "[can][transport]") {
  for (const char* fault : {"lost", "repeated", "reordered"}) {
    INFO(fault);
    BamReassembler r;
    std::vector<CanFrame> frames = bam_at(0x00, 0.0, 0.05);
    if (std::string(fault) == "lost") frames.erase(frames.begin() + 3);
    if (std::string(fault) == "repeated") frames.insert(frames.begin() + 3, frames[2]);
    if (std::string(fault) == "reordered") std::swap(frames[2], frames[3]);
    CHECK(feed(r, frames).empty());
    CHECK(r.sequence_errors() == 1);
    CHECK(r.completed() == 0);
    CHECK(r.open_sessions() == 0);
    CHECK(r.stray_packets() > 0);  // the packets after the error belong to no session
    // the next announcement starts afresh
    CHECK(feed(r, bam_at(0x00, 5.0, 0.05)).size() == 1);
  }
}

TEST_CASE("sessions from two source addresses interleave; a new announcement aborts the old", "[can][transport]") {
  std::vector<std::uint8_t> other = ec1_payload();
  other[19] = 0x34;
  const std::vector<CanFrame> a = bam_at(0x00, 0.0, 0.05);
  const std::vector<CanFrame> b = bam_at(0x01, 0.01, 0.05, other);
  std::vector<CanFrame> mixed;
  for (std::size_t j = 0; j < a.size(); ++j) {
    mixed.push_back(a[j]);
    mixed.push_back(b[j]);
  }
  BamReassembler r;
  const auto done = feed(r, mixed);
  REQUIRE(done.size() == 2);
  CHECK(done[0].source_address == 0x00);
  CHECK(done[0].data == ec1_payload());
  CHECK(done[1].source_address == 0x01);
  CHECK(done[1].data == other);

  BamReassembler restarted;
  std::vector<CanFrame> frames = bam_at(0x00, 0.0, 0.05);
  frames.resize(3);  // announcement and two packets, then the sender starts over
  for (const CanFrame& f : bam_at(0x00, 0.2, 0.05)) frames.push_back(f);
  const auto again = feed(restarted, frames);
  REQUIRE(again.size() == 1);
  CHECK(again[0].data == ec1_payload());
  CHECK(restarted.aborted() == 1);
}

TEST_CASE("more than 750 ms between packets drops the session", "[can][transport]") {
  BamReassembler r;
  std::vector<CanFrame> slow = bam_at(0x00, 0.0, 0.05);
  for (std::size_t j = 4; j < slow.size(); ++j) slow[j].t_s += 0.751;  // a 801 ms gap before packet 4
  CHECK(feed(r, slow).empty());
  CHECK(r.timeouts() == 1);
  CHECK(r.sequence_errors() == 0);
  BamReassembler in_time;
  std::vector<CanFrame> late = bam_at(0x00, 0.0, 0.05);
  for (std::size_t j = 4; j < late.size(); ++j) late[j].t_s += 0.699;  // a 749 ms gap: still in time
  CHECK(feed(in_time, late).size() == 1);
  CHECK(in_time.timeouts() == 0);
  // a session is expired by the passing of time too, whoever's frame shows it
  BamReassembler idle;
  std::vector<CanFrame> cut = bam_at(0x00, 0.0, 0.05);
  cut.resize(2);
  feed(idle, cut);
  CHECK(idle.open_sessions() == 1);
  idle.expire(0.05 + 0.76);
  CHECK(idle.open_sessions() == 0);
  CHECK(idle.timeouts() == 1);
}

TEST_CASE("the decoder reassembles EC1 into engine_reference_torque by the catalog", "[can][transport][decoder]") {
  const MessageCatalog& truck = message_catalog("j1939_truck");
  CanDecoder decoder(truck);
  SignalSnapshot snapshot(truck.signals().size());
  const std::size_t ref = truck.signals().find(bus_signal::kEngineReferenceTorque);
  REQUIRE(ref != SignalSet::kAbsent);
  for (const CanFrame& f : bam_at(0x00, 2.0, 0.05)) decoder.decode(f, snapshot);
  CHECK(snapshot.value(ref) == 1109.0);
  CHECK(snapshot.get(ref).t_s == Approx(2.30));
  CHECK(snapshot.get(ref).count == 1);
  CHECK(decoder.unknown_frames() == 0);
  // from another SA: not the catalog's sender (the engine, SA 0), so ignored by the default rule
  for (const CanFrame& f : bam_at(0x05, 3.0, 0.05)) decoder.decode(f, snapshot);
  CHECK(snapshot.get(ref).count == 1);
  CHECK(decoder.ignored_values(ref) == 1);
  // a reassembled PGN the catalog lacks is one unknown message
  for (CanFrame f : bam_frames(/* pgn = */ 65226, 0x00, ec1_payload())) decoder.decode(f, snapshot);
  CHECK(decoder.unknown_frames() == 1);
  CHECK(decoder.transport().completed() == 3);
  // not available (0xFFFF) decodes as NaN
  std::vector<std::uint8_t> na = ec1_payload();
  na[19] = na[20] = 0xFF;
  for (const CanFrame& f : bam_at(0x00, 9.0, 0.05, na)) decoder.decode(f, snapshot);
  CHECK(std::isnan(snapshot.value(ref)));
}

}  // namespace
}  // namespace wb
