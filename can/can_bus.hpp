#pragma once
/// @file
/// The simulated bus: every message of the vehicle's catalog sent at its own period, phase, jitter
/// and drop rate, its signals sampled from the truth at the frame's own time and encoded per the
/// catalog.
///
/// Input per tick: the truth at the tick's start and end. Output: the frames on the bus in
/// (before.t_s, after.t_s], in time order, each stamped with its own time (not the tick's) to the
/// microsecond, as SocketCAN and candump stamp them (so a log holds the times exactly).
/// Frame k of message m is nominally at t = k·period_m + phase_m, moved by a uniform jitter in
/// ±jitter_m (stream "bus.jitter") and lost with probability drop_m (stream "bus.drop"); its
/// signals come from Sensors at interpolate_truth(before, after, t). Bytes carrying no signal are
/// 0xFF (not available). Frames are generated in global time order (ties: catalog order), so the
/// random draws, and the frame times, do not depend on the tick length.

#include <cstdint>
#include <vector>

#include "can/can_frame.hpp"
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
};

/// The timing of every message of a catalog, in catalog order.
struct BusOptions {
  std::vector<MessageTiming> messages;  ///< one per catalog message

  /// The default timing of a catalog: each message at its period, phase (i + 1)/(n + 1) of its
  /// period (so the messages do not all start together), no jitter, no drops.
  static BusOptions defaults(const MessageCatalog& catalog);
  /// The default timing of catalog message i sent every `period_s`.
  static MessageTiming default_timing(const MessageCatalog& catalog, std::size_t i, double period_s);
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

 private:
  struct Schedule {
    double next_t_s = 0.0;   // time of the next frame, jitter included [s]
    std::int64_t next_k = 0; // its index k
  };

  void schedule(std::size_t m);  // sets next_t_s of message m from its next_k
  void encode(std::size_t m, double t_s, CanFrame& frame);

  const MessageCatalog& catalog_;
  BusOptions options_;
  Sensors sensors_;
  TruthHistory history_;  // what the sensors look back on
  std::vector<Schedule> schedule_;
  RandomStream jitter_;
  RandomStream drop_;
  std::uint64_t dropped_frames_ = 0;
  bool first_interval_ = true;  // the first emit covers [before, after], later ones (before, after]
};

}  // namespace wb
