#include "can/can_bus.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "can/j1939_codec.hpp"
#include "can/j1939_transport.hpp"
#include "core/error.hpp"
#include "core/parameter_check.hpp"

namespace wb {

namespace {

constexpr double kMaxPeriodS = 10.0;
constexpr std::uint8_t kNotAvailableByte = 0xFF;
constexpr std::uint8_t kClassicDlc = 8;
constexpr double kMicrosecondsPerS = 1e6;
constexpr std::uint32_t kSourceAddressMask = 0xFF;

// The catalog's signals a sensor measures (those not from the ECUs' calibration).
SignalSet measured_signals(const MessageCatalog& catalog) {
  std::vector<bool> calibrated(catalog.signals().size(), false);
  for (const MessageSpec& m : catalog.messages()) {
    for (const SignalSpec& s : m.signals) {
      if (s.index != SignalSet::kAbsent && s.from_calibration) calibrated[s.index] = true;
    }
  }
  SignalSet measured;
  for (std::size_t i = 0; i < catalog.signals().size(); ++i) {
    if (!calibrated[i]) measured.add({catalog.signals().name(i), catalog.signals().unit(i)});
  }
  return measured;
}

std::vector<std::size_t> sensor_indices(const MessageCatalog& catalog, const SignalSet& measured) {
  std::vector<std::size_t> index(catalog.signals().size(), SignalSet::kAbsent);
  for (std::size_t i = 0; i < index.size(); ++i) {
    index[i] = measured.find({catalog.signals().name(i), catalog.signals().unit(i)});
  }
  return index;
}

// The order frames win arbitration in: the identifier bits as they go on the wire (base id, then
// RTR/SRR and IDE, then the extension); a standard frame beats an extended one of the same base id.
std::uint64_t arbitration_key(const CanFrame& f) {
  if (!f.extended) return std::uint64_t{f.id} << 20;
  return std::uint64_t{f.id >> 18} << 20 | std::uint64_t{3} << 18 | (f.id & 0x3FFFFu);
}

}  // namespace

MessageTiming BusOptions::default_timing(const MessageSpec& message, double period_s) {
  return {period_s, message.phase_fraction * period_s, /* jitter_s = */ 0.0, /* drop_probability = */ 0.0};
}

BusOptions BusOptions::defaults(const MessageCatalog& catalog) {
  BusOptions options;
  for (const MessageSpec& m : catalog.messages()) options.messages.push_back(default_timing(m, m.period_s));
  return options;
}

void BusOptions::validate(const MessageCatalog& catalog) const {
  WB_CHECK(messages.size() == catalog.messages().size(), "bus options need one timing per catalog message");
  for (std::size_t i = 0; i < messages.size(); ++i) {
    const MessageSpec& message = catalog.messages()[i];
    const std::string& key = message.key;
    const MessageTiming& t = messages[i];
    require_in(fmt::format("bus.{}.period_s", key), t.period_s, Interval::open_closed(0.0, kMaxPeriodS));
    require_in(fmt::format("bus.{}.phase_s", key), t.phase_s, Interval::closed_open(0.0, t.period_s));
    require_in(fmt::format("bus.{}.jitter_s", key), t.jitter_s, Interval::closed_open(0.0, 0.5 * t.period_s));
    require_in(fmt::format("bus.{}.drop_probability", key), t.drop_probability, Interval::closed(0.0, 1.0));
    if (message.multi_packet()) {
      require_in(fmt::format("bus.{}.packet_interval_s", key), t.packet_interval_s,
                 Interval::closed(j1939_tp::kMinPacketIntervalS, j1939_tp::kMaxPacketIntervalS));
      const double train_s = static_cast<double>(j1939_tp::packet_count(message.size_bytes)) * t.packet_interval_s;
      require_input(train_s + 2.0 * t.jitter_s < t.period_s,
                    fmt::format("bus.{}: its {} packets every packet_interval_s = {} s take {} s, which with the jitter "
                                "must fit in period_s = {} s",
                                key, j1939_tp::packet_count(message.size_bytes), t.packet_interval_s, train_s, t.period_s));
    }
  }
  require_input(std::find(std::begin(kBitRates), std::end(kBitRates), bit_rate_bps) != std::end(kBitRates),
                fmt::format("bus.bit_rate_bps = {} is not one of 125000, 250000, 500000, 1000000", bit_rate_bps));
  require_in("bus.faults burst_loss enter_probability", burst_loss.enter_probability, Interval::closed_open(0.0, 1.0));
  require_in("bus.faults burst_loss exit_probability", burst_loss.exit_probability, Interval::open_closed(0.0, 1.0));
  for (std::size_t f = 0; f < node_faults.size(); ++f) {
    const NodeFault& fault = node_faults[f];
    const std::string where = fmt::format("bus.faults[{}]", f + 1);
    const bool known = std::any_of(catalog.messages().begin(), catalog.messages().end(),
                                   [&](const MessageSpec& m) { return m.transmitter == fault.node; });
    std::string nodes;
    for (const MessageSpec& m : catalog.messages()) {
      if (nodes.find("'" + m.transmitter + "'") == std::string::npos) nodes += (nodes.empty() ? "'" : ", '") + m.transmitter + "'";
    }
    require_input(known, where + ".node = '" + fault.node + "' sends nothing on catalog '" + catalog.name() + "'; its nodes: " + nodes);
    require_in(where + ".start_s", fault.start_s, Interval::closed(0.0, 1e9));
    require_input(fault.end_s > fault.start_s, where + ": the fault must end after it starts");
  }
}

CanBus::CanBus(const MessageCatalog& catalog, const BusOptions& bus, const SensorOptions& sensors,
               const SensorCalibration& calibration, std::uint64_t run_seed)
    : catalog_(catalog),
      options_(bus),
      measured_(measured_signals(catalog)),
      sensor_of_(sensor_indices(catalog, measured_)),
      sensors_(measured_, sensors, calibration, run_seed),
      history_(sensors_.horizon_s()),
      next_t_s_(catalog.messages().size()),
      next_k_(catalog.messages().size()),
      jitter_(run_seed, "bus.jitter"),
      drop_(run_seed, "bus.drop"),
      burst_(run_seed, "bus.burst") {
  options_.validate(catalog_);
  WB_CHECK(!next_t_s_.empty(), "catalog '" + catalog_.name() + "' has no message to send");
  for (std::size_t m = 0; m < next_t_s_.size(); ++m) schedule(m);
  for (std::size_t f = 0; f < options_.node_faults.size(); ++f) {
    if (options_.node_faults[f].kind == NodeFault::Kind::kBusOff) bus_off_order_.push_back(f);
  }
  std::stable_sort(bus_off_order_.begin(), bus_off_order_.end(), [&](std::size_t a, std::size_t b) {
    return options_.node_faults[a].start_s < options_.node_faults[b].start_s;
  });
}

double CanBus::bus_load() const { return last_s_ > start_s_ ? busy_s_ / (last_s_ - start_s_) : 0.0; }

void CanBus::schedule(std::size_t m) {
  const MessageTiming& timing = options_.messages[m];
  const double jitter_s = timing.jitter_s > 0.0 ? (2.0 * jitter_.uniform() - 1.0) * timing.jitter_s : 0.0;
  // The bus starts at t = 0: a jitter cannot move frame 0 before it.
  next_t_s_[m] = std::max(0.0, static_cast<double>(next_k_[m]) * timing.period_s + timing.phase_s + jitter_s);
}

double CanBus::wire_time_s(const CanFrame& frame) const {
  return static_cast<double>(frame_bits(frame, options_.stuffing) + kInterframeBits) / options_.bit_rate_bps;
}

bool CanBus::node_down(std::size_t m, double t_s) const {
  for (const NodeFault& f : options_.node_faults) {
    if (t_s >= f.start_s && t_s < f.end_s && f.node == catalog_.messages()[m].transmitter) return true;
  }
  return false;
}

void CanBus::emit(const TruthSample& before, const TruthSample& after, std::vector<CanFrame>& out) {
  if (first_interval_) {
    start_s_ = before.t_s;
    history_.push(before);
  }
  last_s_ = after.t_s;
  history_.push(after);
  for (;;) {
    // The earliest next frame (ties: the catalog's order), from the due times side by side.
    const std::size_t m = static_cast<std::size_t>(std::min_element(next_t_s_.begin(), next_t_s_.end()) - next_t_s_.begin());
    const double t_s = next_t_s_[m];
    // A transport packet due before the next catalog frame goes first (ties: the catalog's).
    if (!packets_.empty() && packets_.front().frame.t_s < t_s) {
      if (packets_.front().frame.t_s > after.t_s) break;
      Queued packet = std::move(packets_.front());
      packets_.erase(packets_.begin());
      put_on_wire(packet.message, packet.frame, out);
      continue;
    }
    if (t_s > after.t_s) break;
    if (t_s > before.t_s || (first_interval_ && t_s >= before.t_s)) {  // the first call covers its start too
      if (catalog_.messages()[m].multi_packet()) {
        send_multi_packet(m, t_s);
      } else {
        CanFrame frame;
        encode(m, t_s, frame);
        put_on_wire(m, frame, out);
      }
    }
    ++next_k_[m];
    schedule(m);
  }
  if (options_.arbitration) arbitrate(after.t_s, out);
  first_interval_ = false;
}

void CanBus::deliver(const CanFrame& frame, std::vector<CanFrame>& out) {
  out.push_back(frame);
  out.back().t_s = std::round(frame.t_s * kMicrosecondsPerS) / kMicrosecondsPerS;  // the bus's clock, as a logger stamps it
}

void CanBus::put_on_wire(std::size_t m, CanFrame& frame, std::vector<CanFrame>& out) {
  if (node_down(m, frame.t_s)) {
    ++silenced_frames_;
    return;
  }
  bool lost = false;
  const double drop_probability = options_.messages[m].drop_probability;
  if (drop_probability > 0.0 && drop_.uniform() < drop_probability) {
    ++dropped_frames_;
    lost = true;
  }
  const BurstLoss& burst = options_.burst_loss;
  if (burst.enter_probability > 0.0) {
    const double u = burst_.uniform();
    const bool was_bad = burst_bad_;
    burst_bad_ = burst_bad_ ? !(u < burst.exit_probability) : u < burst.enter_probability;
    if (burst_bad_ && !was_bad) ++bursts_;
    if (burst_bad_ && !lost) {
      ++burst_lost_frames_;
      lost = true;
    }
  }
  if (!options_.arbitration) {  // the wire's time is not modelled: no bit counts (a log of millions of frames pays for them)
    ++wire_frames_;
    if (!lost) deliver(frame, out);
    return;
  }
  queue_.push_back({frame, m, lost, order_++});
}

void CanBus::bus_off_flush(double t_s) {
  while (next_bus_off_ < bus_off_order_.size() && options_.node_faults[bus_off_order_[next_bus_off_]].start_s <= t_s) {
    const NodeFault& f = options_.node_faults[bus_off_order_[next_bus_off_++]];
    // What the controller held when it went bus-off is gone.
    const auto gone = std::remove_if(queue_.begin(), queue_.end(), [&](const Queued& q) {
      return q.frame.t_s < f.start_s && catalog_.messages()[q.message].transmitter == f.node;
    });
    silenced_frames_ += static_cast<std::uint64_t>(queue_.end() - gone);
    queue_.erase(gone, queue_.end());
  }
}

void CanBus::arbitrate(double until_s, std::vector<CanFrame>& out) {
  const double bit_s = 1.0 / options_.bit_rate_bps;
  for (;;) {
    if (in_flight_) {
      if (flying_end_s_ > until_s) return;
      const double delay_s = flying_end_s_ - flying_.frame.t_s;
      total_delay_s_ += delay_s;
      max_delay_s_ = std::max(max_delay_s_, delay_s);
      if (!flying_.lost) {
        deliver(flying_.frame, out);
        out.back().t_s = flying_end_s_;
      }
      in_flight_ = false;
      bus_idle_at_s_ = flying_end_s_ + kInterframeBits * bit_s;
    }
    if (queue_.empty()) return;
    double first_due_s = queue_.front().frame.t_s;
    for (const Queued& q : queue_) first_due_s = std::min(first_due_s, q.frame.t_s);
    const double start_s = std::max(bus_idle_at_s_, first_due_s);
    if (start_s > until_s) return;  // frames due up to start_s may not all be generated yet
    const std::size_t before_flush = queue_.size();
    bus_off_flush(start_s);
    if (queue_.size() != before_flush) continue;
    std::size_t w = queue_.size();
    for (std::size_t i = 0; i < queue_.size(); ++i) {
      const Queued& q = queue_[i];
      if (q.frame.t_s > start_s) continue;
      if (w == queue_.size()) {
        w = i;
        continue;
      }
      const Queued& best = queue_[w];
      const std::uint64_t a = arbitration_key(q.frame), b = arbitration_key(best.frame);
      if (a < b || (a == b && (q.frame.t_s < best.frame.t_s || (q.frame.t_s == best.frame.t_s && q.order < best.order)))) w = i;
    }
    flying_ = std::move(queue_[w]);
    queue_.erase(queue_.begin() + static_cast<std::ptrdiff_t>(w));
    in_flight_ = true;
    flying_end_s_ = start_s + static_cast<double>(frame_bits(flying_.frame, options_.stuffing)) * bit_s;
    ++wire_frames_;
    busy_s_ += wire_time_s(flying_.frame);
  }
}

double CanBus::calibration_value(const SignalSpec& signal) const {
  if (signal.signal == bus_signal::kEngineReferenceTorque.name) {
    const double t = sensors_.calibration().reference_torque_nm;
    return t > 0.0 ? t : std::nan("");  // an ECU without one says "not available"
  }
  WB_CHECK(false, "no calibration constant feeds signal '" + signal.signal + "'");
}

std::uint64_t CanBus::field_raw(const SignalSpec& signal, double t_s) {
  const double si = signal.from_calibration ? calibration_value(signal) : sensors_.measure(sensor_of_[signal.index], t_s, history_);
  return encode_raw(signal, si / signal.to_si);
}

void CanBus::encode(std::size_t m, double t_s, CanFrame& frame) {
  const MessageSpec& message = catalog_.messages()[m];
  frame.t_s = t_s;  // due now; stamped when it is delivered (deliver)
  frame.id = message.can_id;
  frame.extended = message.extended;
  frame.dlc = kClassicDlc;
  std::uint64_t payload = ~std::uint64_t{0};  // every byte 0xFF: not available
  for (const SignalSpec& signal : message.signals) {
    if (signal.index == SignalSet::kAbsent) continue;  // nothing measures it: not available
    payload = pack_bits(payload, signal.start_bit, signal.bit_length, field_raw(signal, t_s));
  }
  store_payload(frame.data, payload);
}

void CanBus::send_multi_packet(std::size_t m, double t_s) {
  const MessageSpec& message = catalog_.messages()[m];
  std::vector<std::uint8_t> payload(message.size_bytes, kNotAvailableByte);
  for (const SignalSpec& signal : message.signals) {
    if (signal.index == SignalSet::kAbsent) continue;
    pack_bits(payload.data(), payload.size(), signal.start_bit, signal.bit_length, field_raw(signal, t_s));
  }
  std::vector<CanFrame> frames =
      bam_frames(message.pgn, static_cast<std::uint8_t>(message.can_id & kSourceAddressMask), payload);
  const double interval_s = options_.messages[m].packet_interval_s;
  for (std::size_t j = 0; j < frames.size(); ++j) {
    frames[j].t_s = t_s + static_cast<double>(j) * interval_s;
    Queued packet{frames[j], m, false, 0};
    const auto at = std::upper_bound(packets_.begin(), packets_.end(), packet.frame.t_s,
                                     [](double t, const Queued& q) { return t < q.frame.t_s; });
    packets_.insert(at, std::move(packet));
  }
}

}  // namespace wb
