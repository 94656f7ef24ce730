#include "can/j1939_bus.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "core/parameter_check.hpp"
#include "can/j1939_codec.hpp"

namespace wb {

namespace {

constexpr double kMaxPeriodS = 10.0;
constexpr std::uint8_t kNotAvailableByte = 0xFF;
constexpr std::uint8_t kClassicDlc = 8;

}  // namespace

MessageTiming default_message_timing(MessageIndex index) {
  return default_message_timing(index, j1939_message(index).period_s);
}

MessageTiming default_message_timing(MessageIndex index, double period_s) {
  const double phase_fraction =
      static_cast<double>(static_cast<std::size_t>(index) + 1) / static_cast<double>(kMessageCount + 1);
  return {period_s, phase_fraction * period_s, /* jitter_s = */ 0.0, /* drop_probability = */ 0.0};
}

std::array<MessageTiming, kMessageCount> BusOptions::default_timings() {
  std::array<MessageTiming, kMessageCount> timings{};
  for (std::size_t i = 0; i < kMessageCount; ++i) {
    timings[i] = default_message_timing(static_cast<MessageIndex>(i));
  }
  return timings;
}

void BusOptions::validate() const {
  for (std::size_t i = 0; i < kMessageCount; ++i) {
    const std::string_view key = j1939_messages()[i].key;
    const MessageTiming& t = messages[i];
    require_in(fmt::format("bus.{}.period_s", key), t.period_s,
               Interval::open_closed(0.0, kMaxPeriodS));
    require_in(fmt::format("bus.{}.phase_s", key), t.phase_s, Interval::closed_open(0.0, t.period_s));
    require_in(fmt::format("bus.{}.jitter_s", key), t.jitter_s,
               Interval::closed_open(0.0, 0.5 * t.period_s));
    require_in(fmt::format("bus.{}.drop_probability", key), t.drop_probability,
               Interval::closed(0.0, 1.0));
  }
}

J1939Bus::J1939Bus(const BusOptions& bus, const SensorOptions& sensors, double reference_torque_nm,
                   std::uint64_t run_seed)
    : options_(bus),
      sensors_(sensors, reference_torque_nm, run_seed),
      jitter_(run_seed, "bus.jitter"),
      drop_(run_seed, "bus.drop") {
  options_.validate();
  for (std::size_t m = 0; m < kMessageCount; ++m) {
    can_ids_[m] = j1939_can_id(j1939_messages()[m]);
    schedule(m);
  }
}

void J1939Bus::schedule(std::size_t m) {
  const MessageTiming& timing = options_.messages[m];
  Schedule& s = schedule_[m];
  const double jitter_s =
      timing.jitter_s > 0.0 ? (2.0 * jitter_.uniform() - 1.0) * timing.jitter_s : 0.0;
  // The bus starts at t = 0: a jitter cannot move frame 0 before it.
  s.next_t_s = std::max(0.0, static_cast<double>(s.next_k) * timing.period_s + timing.phase_s + jitter_s);
}

void J1939Bus::emit(const TruthSample& before, const TruthSample& after,
                    std::vector<CanFrame>& out) {
  for (;;) {
    std::size_t m = 0;
    for (std::size_t i = 1; i < kMessageCount; ++i) {
      if (schedule_[i].next_t_s < schedule_[m].next_t_s) m = i;
    }
    const double t_s = schedule_[m].next_t_s;
    if (t_s > after.t_s) {
      first_interval_ = false;
      return;
    }
    if (t_s > before.t_s || (first_interval_ && t_s >= before.t_s)) {  // the first call covers its start too
      const double drop_probability = options_.messages[m].drop_probability;
      if (drop_probability > 0.0 && drop_.uniform() < drop_probability) {
        ++dropped_frames_;
      } else {
        out.emplace_back();
        encode(m, interpolate_truth(before, after, t_s), out.back());
      }
    }
    ++schedule_[m].next_k;
    schedule(m);
  }
}

void J1939Bus::encode(std::size_t m, const TruthSample& truth, CanFrame& frame) {
  frame.t_s = truth.t_s;
  frame.id = can_ids_[m];
  frame.extended = true;
  frame.dlc = kClassicDlc;
  frame.data.fill(kNotAvailableByte);
  const MessageSpec& message = j1939_messages()[m];
  for (std::size_t i = 0; i < message.signal_count; ++i) {
    const SignalSpec& signal = message.signals[i];
    const double physical = sensors_.measure(signal.id, truth) / signal.to_si;
    pack_bits(frame.data, signal.start_bit, signal.bit_length, encode_raw(signal, physical));
  }
}

}  // namespace wb
