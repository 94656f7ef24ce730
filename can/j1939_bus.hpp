#pragma once
/// @file
/// The simulated J1939 bus: every catalog message sent at its own period, phase, jitter and drop
/// rate, its signals sampled from the truth at the frame's own time and encoded per the catalog.
///
/// Input per tick: the truth at the tick's start and end. Output: the frames on the bus in
/// (before.t_s, after.t_s], in time order, each stamped with its exact time (not the tick's).
/// Frame k of message m is nominally at t = k·period_m + phase_m, moved by a uniform jitter in
/// ±jitter_m (stream "bus.jitter") and lost with probability drop_m (stream "bus.drop"); its
/// signals come from Sensors at interpolate_truth(before, after, t). Bytes carrying no signal are
/// 0xFF (not available). Frames are generated in global time order (ties: catalog order), so the
/// random draws, and the frame times, do not depend on the tick length.

#include <array>
#include <cstdint>
#include <vector>

#include "can/can_frame.hpp"
#include "can/j1939_catalog.hpp"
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
};

/// The default timing of catalog message i sent every `period_s`: phase (i + 1)/(kMessageCount + 1)
/// of the period (so the messages do not all start together), no jitter, no drops.
MessageTiming default_message_timing(MessageIndex index, double period_s);
/// default_message_timing() at the message's catalog period.
MessageTiming default_message_timing(MessageIndex index);

/// The timing of every catalog message.
struct BusOptions {
  /// Timing per catalog message, in MessageIndex order; defaults from default_message_timing().
  std::array<MessageTiming, kMessageCount> messages = default_timings();

  /// The timing of one message.
  MessageTiming& timing(MessageIndex index) { return messages[static_cast<std::size_t>(index)]; }
  /// The timing of one message.
  const MessageTiming& timing(MessageIndex index) const {
    return messages[static_cast<std::size_t>(index)];
  }
  /// Throws InputError naming the first value outside its range, e.g.
  /// "bus.ccvs1.period_s = -1 is outside (0, 10]".
  void validate() const;
  /// default_message_timing() of every message.
  static std::array<MessageTiming, kMessageCount> default_timings();
};

/// Generates the frames of the catalog messages from the truth.
class J1939Bus {
 public:
  /// Validates both option sets; every random stream derives from run_seed.
  J1939Bus(const BusOptions& bus, const SensorOptions& sensors, double reference_torque_nm,
           std::uint64_t run_seed);

  /// Appends, in time order, the frames whose time falls in (before.t_s, after.t_s] — the first call
  /// also takes a frame at before.t_s itself (a phase of 0). Calls must cover consecutive intervals;
  /// frames at or before before.t_s that were not emitted are lost.
  void emit(const TruthSample& before, const TruthSample& after, std::vector<CanFrame>& out);

  /// Frames lost to drop_probability so far.
  std::uint64_t dropped_frames() const { return dropped_frames_; }

 private:
  struct Schedule {
    double next_t_s = 0.0;   // time of the next frame, jitter included [s]
    std::int64_t next_k = 0; // its index k
  };

  void schedule(std::size_t m);  // sets next_t_s of message m from its next_k
  void encode(std::size_t m, const TruthSample& truth, CanFrame& frame);

  BusOptions options_;
  Sensors sensors_;
  std::array<std::uint32_t, kMessageCount> can_ids_{};
  std::array<Schedule, kMessageCount> schedule_{};
  RandomStream jitter_;
  RandomStream drop_;
  std::uint64_t dropped_frames_ = 0;
  bool first_interval_ = true;  // the first emit covers [before, after], later ones (before, after]
};

}  // namespace wb
