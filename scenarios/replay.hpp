#pragma once
/// @file
/// `weighbridge replay`: the estimators run on a recorded CAN log instead of the simulated bus. The
/// log enters where the closed loop's frames do (EstimatorBank), so the same estimator code sees
/// the same kind of input; a log the simulator wrote, replayed with the tick and trace period of its
/// run, gives that run's estimates bit for bit.
///
/// The user's DBC says what the log's messages hold; a map file says which of its signals feeds
/// each estimator input, in which unit, from which source address:
///   [inputs.wheel_speed]
///   message = "CCVS1"
///   signal = "WheelBasedVehicleSpeed"
///   unit = "km/h"            # the DBC signal's physical unit, converted to the input's SI unit
///   source_address = 0       # optional: an SA 0..253 or "any"; default the DBC message's own
/// The inputs are the signals of core/signal_snapshot.hpp's bus_signal (docs/replay.md lists them
/// with their SI units and the units each accepts).

#include <cstdint>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "can/can_decoder.hpp"
#include "core/error.hpp"
#include "can/message_catalog.hpp"
#include "scenarios/grade_reference.hpp"
#include "scenarios/run_metrics.hpp"
#include "scenarios/scenario.hpp"
#include "scenarios/toml_reader.hpp"

namespace wb {

/// One estimator input and the log signal that feeds it.
struct SignalMapEntry {
  std::string input;           ///< estimator input (a bus_signal name)
  std::string message;         ///< DBC message name
  std::string signal;          ///< DBC signal name
  std::string unit;            ///< the DBC signal's physical unit
  int source_address = DecoderOptions::kCatalogSender;  ///< SA preference (DecoderOptions)
  SourceLocation where;        ///< its table in the map file
};

/// A map file: which log signal feeds each input.
struct SignalMap {
  std::string path;                   ///< the file, for messages
  std::vector<SignalMapEntry> inputs; ///< in the order of bus_signal
};

/// Reads a map file; an unknown input, a missing key or a unit that is not one of the input's is an
/// InputError with file, line and key.
SignalMap load_signal_map(const std::string& path);
/// The same, from the parsed root table of a map file.
SignalMap read_signal_map(TomlTable& root);

/// The DBC's catalog with each mapped signal feeding its input (unmapped ones feed nothing), and
/// the decoder's source-address preferences. A message or signal the DBC does not have, or one
/// signal mapped twice, is an InputError at the map file's entry.
MessageCatalog mapped_catalog(const MessageCatalog& dbc, const SignalMap& map, DecoderOptions& decoder);

/// How to replay.
struct ReplayOptions {
  std::string log_path;                   ///< candump or ASC log
  std::string dbc_path;                   ///< the log's DBC
  std::string map_path;                   ///< map file
  std::string vehicle_path;               ///< vehicle file of the nominal vehicle
  std::vector<std::string> estimators;    ///< estimator types, each with its default options
  std::string estimators_path;            ///< a TOML file whose [[estimator]] tables add estimators with options (may be empty)
  double tick_s = 0.01;                   ///< the estimates are read at the end of each tick [s]
  double trace_period_s = 0.1;            ///< estimates.csv rows every this long [s], whole ticks
  std::optional<double> true_mass_kg;     ///< a weighbridge ticket: then metrics are scored
  std::string grade_reference_path;       ///< CSV `t_s,grade_pct` (scenarios/grade_reference.hpp) scoring the grade; needs true_mass_kg (may be empty)
  double score_after_s = 0.0;             ///< the scored window starts here [s]
  /// Throws InputError naming the first option outside its range.
  void validate() const;
};

/// What a replay read and made.
struct ReplayResult {
  std::uint64_t frames = 0;         ///< frames read from the log
  std::uint64_t skipped_lines = 0;  ///< bad lines skipped
  std::vector<InputError> bad_lines;  ///< the first of them
  std::uint64_t unknown_frames = 0; ///< frames of identifiers the DBC does not have
  double duration_s = 0.0;          ///< time of the last tick replayed [s]
  std::vector<std::string> estimator_names;
  std::vector<EstimatorMetrics> metrics;  ///< per estimator, when a true mass was given
};

/// Replays the log into the estimators, writing estimates.csv rows to `estimates_csv`. With a grade
/// reference, each tick's truth grade is the reference's at the tick's end (NaN, so not scored,
/// outside the reference's rows).
ReplayResult replay(const ReplayOptions& options, std::ostream& estimates_csv);

/// Replays and writes estimates.csv and metrics.json into `directory` (all or nothing: the options
/// and the grade reference are checked before the directory is staged, and any later error leaves
/// no trace).
ReplayResult replay_to_directory(const ReplayOptions& options, const std::string& directory);

}  // namespace wb
