#include "can/can_bus.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "can/j1939_codec.hpp"
#include "core/error.hpp"
#include "core/parameter_check.hpp"

namespace wb {

namespace {

constexpr double kMaxPeriodS = 10.0;
constexpr std::uint8_t kNotAvailableByte = 0xFF;
constexpr std::uint8_t kClassicDlc = 8;
constexpr double kMicrosecondsPerS = 1e6;

}  // namespace

MessageTiming BusOptions::default_timing(const MessageCatalog& catalog, std::size_t i, double period_s) {
  const double phase_fraction = static_cast<double>(i + 1) / static_cast<double>(catalog.messages().size() + 1);
  return {period_s, phase_fraction * period_s, /* jitter_s = */ 0.0, /* drop_probability = */ 0.0};
}

BusOptions BusOptions::defaults(const MessageCatalog& catalog) {
  BusOptions options;
  for (std::size_t i = 0; i < catalog.messages().size(); ++i) {
    options.messages.push_back(default_timing(catalog, i, catalog.messages()[i].period_s));
  }
  return options;
}

void BusOptions::validate(const MessageCatalog& catalog) const {
  WB_CHECK(messages.size() == catalog.messages().size(), "bus options need one timing per catalog message");
  for (std::size_t i = 0; i < messages.size(); ++i) {
    const std::string& key = catalog.messages()[i].key;
    const MessageTiming& t = messages[i];
    require_in(fmt::format("bus.{}.period_s", key), t.period_s, Interval::open_closed(0.0, kMaxPeriodS));
    require_in(fmt::format("bus.{}.phase_s", key), t.phase_s, Interval::closed_open(0.0, t.period_s));
    require_in(fmt::format("bus.{}.jitter_s", key), t.jitter_s, Interval::closed_open(0.0, 0.5 * t.period_s));
    require_in(fmt::format("bus.{}.drop_probability", key), t.drop_probability, Interval::closed(0.0, 1.0));
  }
}

CanBus::CanBus(const MessageCatalog& catalog, const BusOptions& bus, const SensorOptions& sensors,
               const SensorCalibration& calibration, std::uint64_t run_seed)
    : catalog_(catalog),
      options_(bus),
      sensors_(catalog.signals(), sensors, calibration, run_seed),
      history_(sensors_.horizon_s()),
      schedule_(catalog.messages().size()),
      jitter_(run_seed, "bus.jitter"),
      drop_(run_seed, "bus.drop") {
  options_.validate(catalog_);
  for (std::size_t m = 0; m < schedule_.size(); ++m) schedule(m);
}

void CanBus::schedule(std::size_t m) {
  const MessageTiming& timing = options_.messages[m];
  Schedule& s = schedule_[m];
  const double jitter_s = timing.jitter_s > 0.0 ? (2.0 * jitter_.uniform() - 1.0) * timing.jitter_s : 0.0;
  // The bus starts at t = 0: a jitter cannot move frame 0 before it.
  s.next_t_s = std::max(0.0, static_cast<double>(s.next_k) * timing.period_s + timing.phase_s + jitter_s);
}

void CanBus::emit(const TruthSample& before, const TruthSample& after, std::vector<CanFrame>& out) {
  if (first_interval_) history_.push(before);
  history_.push(after);
  for (;;) {
    std::size_t m = 0;
    for (std::size_t i = 1; i < schedule_.size(); ++i) {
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
        encode(m, t_s, out.back());
      }
    }
    ++schedule_[m].next_k;
    schedule(m);
  }
}

void CanBus::encode(std::size_t m, double t_s, CanFrame& frame) {
  const MessageSpec& message = catalog_.messages()[m];
  frame.t_s = std::round(t_s * kMicrosecondsPerS) / kMicrosecondsPerS;  // the bus's clock, as a logger stamps it
  frame.id = message.can_id;
  frame.extended = message.extended;
  frame.dlc = kClassicDlc;
  frame.data.fill(kNotAvailableByte);
  for (const SignalSpec& signal : message.signals) {
    if (signal.index == SignalSet::kAbsent) continue;  // nothing measures it: not available
    const double physical = sensors_.measure(signal.index, t_s, history_) / signal.to_si;
    pack_bits(frame.data, signal.start_bit, signal.bit_length, encode_raw(signal, physical));
  }
}

}  // namespace wb
