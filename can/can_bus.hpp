#pragma once
/// @file
/// The simulated bus: every message of the vehicle's catalog sent at its own period, phase, jitter
/// and drop rate, its signals sampled from the truth at the frame's own time and encoded per the
/// catalog; multi-packet messages by the J1939 transport protocol; optionally the wire's
/// arbitration and the faults of real buses (docs/can_bus.md, "Timing and faults").
///
/// Input per tick: the truth at the tick's start and end. Output: the frames on the bus in
/// (before.t_s, after.t_s], in time order, each stamped with its own time (not the tick's) to the
/// microsecond, as SocketCAN and candump stamp them (so a log holds the times exactly).
/// Frame k of message m is due at t = k·period_m + phase_m, moved by a uniform jitter in
/// ±jitter_m (stream "bus.jitter") and lost with probability drop_m (stream "bus.drop"); its
/// signals come from Sensors at interpolate_truth(before, after, t) (a signal from_calibration,
/// SPN 544, from the SensorCalibration). Bytes carrying no signal are 0xFF (not available). A
/// multi-packet message (MessageSpec::multi_packet) is sampled when due and broadcast by BAM: the
/// TP.CM_BAM at t, TP.DT packet j at t + j·packet_interval_m, each packet a frame of its own (lost,
/// delayed or silenced like any other). Frames are generated in global time order (ties: catalog
/// order, then transport packets), so the random draws, and the frame times, do not depend on the
/// tick length.
///
/// The wire (bit_rate_bps, stuffing): each frame occupies frame_bits() + 3 intermission bits.
/// Without arbitration (the default) a frame is delivered at its due time, as if the wire were
/// free. With arbitration, a due frame waits in its node's queue until the bus is idle; of the
/// frames waiting when it becomes idle the lowest identifier wins; a frame is delivered at its end
/// of frame, start + frame_bits/bit_rate, and the next may start 3 bit times later.
///
/// Losses (drop_probability and burst_loss) happen at the receiver: the frame was on the wire (its
/// bits count in the load) but the decoder never sees it. burst_loss is a Gilbert model, one chain
/// for the whole bus stepped once per frame on the wire (stream "bus.burst"): from good to bad with
/// probability enter, from bad to good with probability exit, every frame sent in the bad state
/// lost; the long-run loss rate is enter/(enter + exit), the mean burst 1/exit frames. Node faults
/// (silent_node, bus_off) stop a transmitter: its frames due in [start_s, end_s) are never sent
/// (not on the wire); a bus-off also discards the node's frames still waiting in its queue.

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "can/can_frame.hpp"
#include "can/can_frame_timing.hpp"
#include "can/message_catalog.hpp"
#include "can/sensors.hpp"
#include "core/random_stream.hpp"
#include "core/truth_sample.hpp"

namespace wb {

/// When one message is sent, and how reliably.
struct MessageTiming {
  double period_s = 0.1;          ///< transmission period [s], in (0, 10]
  double phase_s = 0.0;           ///< time of frame 0 [s], in [0, period_s)
  double jitter_s = 0.0;          ///< half-width of the uniform jitter [s], in [0, period_s / 2)
  double drop_probability = 0.0;  ///< probability a frame is lost, in [0, 1]
  /// Multi-packet messages: time between BAM packets [s], in [0.05, 0.2] (J1939-21); and the whole
  /// train, packets × interval, must fit in the period.
  double packet_interval_s = 0.05;
};

/// A two-state Gilbert model of bursts of lost frames (see the file comment). Off when enter is 0.
struct BurstLoss {
  double enter_probability = 0.0;  ///< good → bad, per frame, in [0, 1)
  double exit_probability = 1.0;   ///< bad → good, per frame, in (0, 1]
  /// Long-run fraction of frames lost: enter/(enter + exit).
  double loss_rate() const { return enter_probability / (enter_probability + exit_probability); }
  /// Mean length of a burst [frames]: 1/exit.
  double mean_burst_frames() const { return 1.0 / exit_probability; }
};

/// A transmitter that stops sending for a while.
struct NodeFault {
  /// What happens to the node.
  enum class Kind {
    kSilentNode,  ///< it stops transmitting (a crashed or unpowered ECU), for an interval or for good
    kBusOff,      ///< its controller is bus-off: its queue is discarded, it sends nothing, then recovers
  };
  Kind kind = Kind::kSilentNode;  ///< what happens
  std::string node;               ///< the transmitter, as the catalog names it (MessageSpec::transmitter)
  double start_s = 0.0;           ///< from [s], ≥ 0
  double end_s = std::numeric_limits<double>::infinity();  ///< until [s], > start_s (∞: for good)
};

/// The timing of every message of a catalog, in catalog order, and the wire's.
struct BusOptions {
  /// Bit rates a J1939 or vehicle CAN bus runs at [bit/s].
  static constexpr double kBitRates[] = {125000.0, 250000.0, 500000.0, 1000000.0};
  /// Bits a bus-off controller waits before it may send again: 128 × 11 recessive bits (ISO 11898-1).
  static constexpr double kBusOffRecoveryBits = 128.0 * 11.0;

  std::vector<MessageTiming> messages;  ///< one per catalog message
  double bit_rate_bps = 250000.0;       ///< the wire's bit rate [bit/s] (J1939-11: 250 kbit/s), one of kBitRates
  bool arbitration = false;             ///< queue and arbitrate frames on the wire (off: each at its due time)
  StuffingModel stuffing = StuffingModel::kExact;  ///< how frame lengths count stuff bits
  BurstLoss burst_loss;                 ///< bursts of lost frames (off by default)
  std::vector<NodeFault> node_faults;   ///< silent nodes and bus-off periods

  /// The default timing of a catalog: each message at its period and its phase fraction of it
  /// (MessageSpec::phase_fraction), no jitter, no drops, no arbitration, no faults.
  static BusOptions defaults(const MessageCatalog& catalog);
  /// The default timing of `message` sent every `period_s`: the same share of the period for its phase.
  static MessageTiming default_timing(const MessageSpec& message, double period_s);
  /// Throws InputError naming the first value outside its range, e.g.
  /// "bus.ccvs1.period_s = -1 is outside (0, 10]".
  void validate(const MessageCatalog& catalog) const;
};

/// Generates the frames of a catalog's messages from the truth.
class CanBus {
 public:
  /// Validates both option sets; every random stream derives from run_seed. `catalog` must outlive it.
  CanBus(const MessageCatalog& catalog, const BusOptions& bus, const SensorOptions& sensors,
         const SensorCalibration& calibration, std::uint64_t run_seed);

  /// Appends, in time order, the frames whose time falls in (before.t_s, after.t_s] — the first call
  /// also takes a frame at before.t_s itself (a phase of 0). Calls must cover consecutive intervals;
  /// frames at or before before.t_s that were not emitted are lost.
  void emit(const TruthSample& before, const TruthSample& after, std::vector<CanFrame>& out);

  /// Frames lost to drop_probability so far.
  std::uint64_t dropped_frames() const { return dropped_frames_; }
  /// Frames lost to burst_loss so far (a frame lost to drop_probability too counts in dropped_frames only).
  std::uint64_t burst_lost_frames() const { return burst_lost_frames_; }
  /// Bursts of burst_loss so far (runs of consecutive frames on the wire sent in the bad state).
  std::uint64_t bursts() const { return bursts_; }
  /// Frames not sent because their node was silent or bus-off.
  std::uint64_t silenced_frames() const { return silenced_frames_; }
  /// Frames put on the wire so far (delivered or lost at the receiver).
  std::uint64_t wire_frames() const { return wire_frames_; }
  /// Time the wire was busy with frames and their intermissions so far [s], with arbitration
  /// (without it the wire's time is not modelled and this is 0).
  double busy_s() const { return busy_s_; }
  /// Fraction of the time emitted so far that the wire was busy: busy_s / elapsed (with arbitration).
  double bus_load() const;
  /// Sum over delivered and lost frames of (end of frame − due time) with arbitration [s]; 0 without.
  double total_delay_s() const { return total_delay_s_; }
  /// Largest such delay so far [s].
  double max_delay_s() const { return max_delay_s_; }

 private:
  struct Queued {  // a frame due and not yet sent
    CanFrame frame;  // t_s: due time
    std::size_t message = 0;
    bool lost = false;  // lost at the receiver
    std::uint64_t order = 0;  // generation order, the last tie-break
  };

  void schedule(std::size_t m);  // sets next_t_s_[m] from next_k_[m]
  void encode(std::size_t m, double t_s, CanFrame& frame);
  void send_multi_packet(std::size_t m, double t_s);
  double calibration_value(const SignalSpec& signal) const;
  // The raw field of a signal a frame sent at t_s carries: its sensor's reading, or its constant.
  std::uint64_t field_raw(const SignalSpec& signal, double t_s);
  bool node_down(std::size_t m, double t_s) const;
  void put_on_wire(std::size_t m, CanFrame& frame, std::vector<CanFrame>& out);
  static void deliver(const CanFrame& frame, std::vector<CanFrame>& out);  // stamps it to the microsecond
  void arbitrate(double until_s, std::vector<CanFrame>& out);
  void bus_off_flush(double t_s);
  double wire_time_s(const CanFrame& frame) const;

  const MessageCatalog& catalog_;
  BusOptions options_;
  SignalSet measured_;                 // the catalog's signals a sensor measures
  std::vector<std::size_t> sensor_of_; // per catalog signal: its index in measured_, or kAbsent
  Sensors sensors_;
  TruthHistory history_;  // what the sensors look back on
  // Per message, the time of its next frame (jitter included) [s], side by side for the search of
  // the earliest at every frame, and that frame's index k.
  std::vector<double> next_t_s_;
  std::vector<std::int64_t> next_k_;
  std::vector<Queued> packets_;        // BAM packets due later, in time order
  RandomStream jitter_;
  RandomStream drop_;
  RandomStream burst_;
  bool burst_bad_ = false;
  std::vector<Queued> queue_;          // arbitration: due, waiting for the wire
  bool in_flight_ = false;             // arbitration: a frame on the wire
  Queued flying_;
  double flying_end_s_ = 0.0;
  double bus_idle_at_s_ = 0.0;         // when the wire may take the next SOF
  std::uint64_t order_ = 0;
  std::size_t next_bus_off_ = 0;       // bus-off faults, sorted by start, flushed so far
  std::vector<std::size_t> bus_off_order_;
  std::uint64_t dropped_frames_ = 0;
  std::uint64_t burst_lost_frames_ = 0;
  std::uint64_t bursts_ = 0;
  std::uint64_t silenced_frames_ = 0;
  std::uint64_t wire_frames_ = 0;
  double busy_s_ = 0.0;
  double total_delay_s_ = 0.0;
  double max_delay_s_ = 0.0;
  double start_s_ = 0.0;
  double last_s_ = 0.0;
  bool first_interval_ = true;  // the first emit covers [before, after], later ones (before, after]
};

}  // namespace wb
