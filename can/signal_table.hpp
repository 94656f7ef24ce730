#pragma once
/// @file
/// A log's frames as a table of decoded signals, one CSV row per frame that carries a selected
/// signal, so that a user can look at a recorded log through any DBC before choosing a replay map
/// (`weighbridge decode`, docs/outputs.md). Values are the DBC's physical values in its units (not
/// SI: the table shows what the bus says).
///
/// - Columns: `t_s`, then one per selected signal, named `MESSAGE.SIGNAL [unit]` (without the
///   brackets when the unit is empty).
/// - A row: a frame of a selected signal's message (from the chosen source address) that carries
///   it: the field lies within the frame's DLC and, for a multiplexed signal, the multiplexor holds
///   its value. Every column holds the last value seen, empty before the first one.
/// - A cell: the name of the raw value when the DBC's VAL_ names it (as cantools prints choices,
///   "NotAvailable" for the J1939 codes the DBC names), `NaN` for a J1939 error or not-available
///   code without a name, else the number in the shortest form that reads back to the same double.
/// - Frames are matched to messages by identifier; in a J1939 DBC an extended frame that no message
///   has exactly matches the message of its PGN, from any source address.

#include <cstdint>
#include <ostream>
#include <string>
#include <unordered_map>
#include <vector>

#include "can/can_frame.hpp"
#include "can/frame_source.hpp"
#include "can/message_catalog.hpp"

namespace wb {


/// A J1939 source address as a user types it, decimal or 0x hex, 0..253; InputError otherwise.
int parse_source_address(const std::string& text);

/// The selected signals of a catalog and their last values, a row at a time.
class SignalTable {
 public:
  /// Every source address (no filter).
  static constexpr int kAnySource = -1;

  /// The signals of `catalog` named in `selection` (a signal's name, which selects it in every
  /// message that has it, or MESSAGE.SIGNAL), in that order; every signal when it is empty.
  /// `source_address` other than kAnySource keeps only extended frames from that SA and needs a
  /// J1939 catalog. `dbc_path` names the catalog in messages. InputError for an unknown name
  /// (listing the nearest ones) or a source address on a catalog that is not J1939. The catalog
  /// must outlive the table.
  SignalTable(const MessageCatalog& catalog, const std::vector<std::string>& selection, int source_address,
              const std::string& dbc_path);

  /// The CSV header line, without its line end.
  std::string header() const;
  /// Takes a frame's values; true when it carried a selected signal (a new row).
  bool decode(const CanFrame& frame);
  /// The CSV row of the last frame decode() took a value from, without its line end.
  std::string row() const;

 private:
  struct Column {
    std::size_t message;  // index in the catalog
    std::size_t signal;   // index in the message
    std::string cell;     // its last value as printed, empty before the first
  };

  std::size_t message_of(const CanFrame& frame) const;

  const MessageCatalog& catalog_;
  int source_address_;
  std::vector<Column> columns_;
  std::vector<std::vector<std::size_t>> columns_of_message_;  // per catalog message
  std::unordered_map<std::uint64_t, std::size_t> message_by_id_;  // exact identifier (bit 32: extended)
  double t_s_ = 0.0;
};

/// Writes the header, then a row per frame of `source` that carries a selected signal, to out;
/// returns the number of rows. Polls for Ctrl-C between frames (Interrupted).
std::uint64_t write_signal_csv(FrameSource& source, SignalTable& table, std::ostream& out);

}  // namespace wb
