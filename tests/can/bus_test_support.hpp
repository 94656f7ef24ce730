#pragma once
// Shared by the bus and decoder tests: a truth ramp and a loop that runs a bus over it.

#include <functional>
#include <vector>

#include "can/can_bus.hpp"
#include "can/j1939_transport.hpp"
#include "core/truth_sample.hpp"

namespace wb::test {

/// The diesel vehicles' catalog the bus tests run.
inline const MessageCatalog& truck_catalog() { return message_catalog("j1939_truck"); }
/// Radius the tests' ECUs compute the wheel-based speed with [m].
inline constexpr double kWheelRadiusM = 0.5;
/// The truck catalog's default timing.
inline BusOptions truck_bus_options() { return BusOptions::defaults(truck_catalog()); }
/// Position of the truck catalog's message with option key `key`.
inline std::size_t message_index(const std::string& key) { return truck_catalog().find_key(key); }
/// Position of the truck catalog's message a frame belongs to (a BAM frame: the catalog's
/// multi-packet message sent from its SA).
inline std::size_t message_of(const CanFrame& frame) {
  const std::uint32_t pgn = pgn_of_can_id(frame.id);
  if (pgn == j1939_tp::kConnectionManagementPgn || pgn == j1939_tp::kDataTransferPgn) {
    const auto& messages = truck_catalog().messages();
    for (std::size_t m = 0; m < messages.size(); ++m) {
      if (messages[m].multi_packet() && (messages[m].can_id & 0xFF) == (frame.id & 0xFF)) return m;
    }
    return MessageCatalog::kNone;
  }
  return truck_catalog().find(frame.id, frame.extended);
}
/// True for a BAM's data packet (TP.DT): a frame that follows its announcement, not due by the schedule.
inline bool is_bam_packet(const CanFrame& frame) { return pgn_of_can_id(frame.id) == j1939_tp::kDataTransferPgn; }
/// Frames on the bus per message m: 1, or the announcement and the packets of a multi-packet one.
inline double frames_per_message(std::size_t m) {
  const MessageSpec& message = truck_catalog().messages()[m];
  return message.multi_packet() ? static_cast<double>(j1939_tp::packet_count(message.size_bytes) + 1) : 1.0;
}
/// A bus of the truck catalog with the tests' calibration.
inline CanBus truck_bus(const BusOptions& options, const SensorOptions& sensors, double reference_torque_nm,
                        std::uint64_t seed) {
  return CanBus(truck_catalog(), options, sensors, SensorCalibration{reference_torque_nm, kWheelRadiusM, 0.0}, seed);
}

/// The index of a truck catalog signal in its SignalSet.
inline std::size_t truck_index(SignalName signal) { return truck_catalog().signals().find(signal); }

/// A snapshot of a catalog's signals, read by name: what the decoder tests look at.
class NamedSnapshot {
 public:
  explicit NamedSnapshot(const MessageCatalog& catalog = truck_catalog())
      : catalog_(&catalog), values_(catalog.signals().size()) {}
  const SignalValue& get(SignalName signal) const { return values_.get(catalog_->signals().find(signal)); }
  double value(SignalName signal) const { return get(signal).value; }
  /// The snapshot itself, for the decoder to fill.
  operator SignalSnapshot&() { return values_; }

 private:
  const MessageCatalog* catalog_;
  SignalSnapshot values_;
};

/// Sensors without any error: values are exact up to quantisation.
inline SensorOptions noise_free() { return SensorOptions::preset("ideal"); }

/// A truck accelerating gently: every continuous quantity linear in time, so interpolation is exact.
inline TruthSample ramp_truth(double t_s) {
  TruthSample truth;
  truth.t_s = t_s;
  truth.speed_mps = 5.0 + 0.5 * t_s;
  truth.wheel_speed_radps = truth.speed_mps / kWheelRadiusM;
  truth.engine_speed_radps = 100.0 + 2.0 * t_s;
  truth.engine_torque_nm = 800.0 + 10.0 * t_s;
  truth.engine_friction_torque_nm = 90.0 + 0.5 * t_s;
  truth.accelerator_pedal = 0.3 + 0.01 * t_s;
  truth.gear = 4 + static_cast<int>(t_s / 5.0);
  truth.brake_applied = false;
  truth.clutch_depressed = false;
  return truth;
}

/// Runs bus over [0, duration_s] in ticks of tick_s; on_tick sees each tick's interval and frames.
inline std::vector<CanFrame> run_bus(
    CanBus& bus, double duration_s, double tick_s,
    const std::function<void(double, double, const std::vector<CanFrame>&)>& on_tick = {}) {
  std::vector<CanFrame> all;
  std::vector<CanFrame> tick_frames;
  const int ticks = static_cast<int>(duration_s / tick_s + 0.5);
  TruthSample before = ramp_truth(0.0);
  for (int i = 1; i <= ticks; ++i) {
    const TruthSample after = ramp_truth(i * tick_s);
    tick_frames.clear();
    bus.emit(before, after, tick_frames);
    if (on_tick) on_tick(before.t_s, after.t_s, tick_frames);
    all.insert(all.end(), tick_frames.begin(), tick_frames.end());
    before = after;
  }
  return all;
}

}  // namespace wb::test
