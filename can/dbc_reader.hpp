#pragma once
/// @file
/// Reads a Vector DBC file ([DBC], docs/references.md) into a MessageCatalog, so that a user's own
/// DBC decodes a recorded log as the shipped catalogs do (docs/can_bus.md, "Reading a DBC").
///
/// What it takes from a DBC:
/// - BO_: identifier (bit 31 set: a 29-bit identifier), name, DLC 0..8, transmitter; Vector's
///   pseudo message VECTOR__INDEPENDENT_SIG_MSG (signals that belong to no message) is left out.
/// - SG_: start bit, length 1..64, `@1` Intel or `@0` Motorola (the start bit is then the MSB's
///   bit number, bit b of byte k being 8k + b), sign, factor (not 0), offset, [min|max], unit,
///   receivers; `M` marks the multiplexor and `m<n>` a signal present when it holds n.
///   Extended multiplexing (`m<n>M`) is refused; SG_MUL_VAL_ is skipped (it only matters to it).
/// - VAL_ on a signal (value names by raw value); VAL_TABLE_ definitions are checked and not kept
///   (a DBC's grammar gives a signal no reference to them).
/// - SIG_VALTYPE_ 1 (float32, 32 bits) and 2 (double, 64 bits).
/// - CM_ BO_ as the message's description; BA_ "GenMsgCycleTime" (or its BA_DEF_DEF_) as its
///   period (0 when neither is given); BA_ "SPN" on a signal.
/// - J1939: `BA_ "ProtocolType" "J1939"` or a message whose VFrameFormat is J1939PG makes the
///   catalog J1939: its extended messages match by PGN whatever the source address, and their
///   unsigned integer fields of 8, 16, 24 or 32 bits or 2- or 4-bit states carry J1939-71's
///   error and not-available codes (SignalCoding::kJ1939). Every other signal is plain.
/// Statements it has no use for (NS_, BS_, BU_, EV_, BA_DEF_ of other attributes, BO_TX_BU_,
/// SIG_GROUP_, SGTYPE_ and the other ';'-terminated ones) are skipped. CM_ strings may span lines
/// and hold \" escapes.
///
/// A syntax error, and anything the catalog could not hold (a duplicate message identifier or
/// signal name in a message, bits outside the DLC, a length of 0 or above 64, a factor of 0, a
/// reference to a message or signal that is not there), is an InputError
/// "path:line:column: expected ..., found '...'" or "path:line:column: <what is wrong>".
/// The catalog is named by the VERSION string, or the file's stem when that is empty.

#include <istream>
#include <string>

#include "can/message_catalog.hpp"

namespace wb {

/// Reads the DBC text of `in`, naming `path` in messages.
MessageCatalog read_dbc(std::istream& in, const std::string& path);

/// Reads the DBC file at `path`; an InputError when it cannot be opened.
MessageCatalog read_dbc_file(const std::string& path);

}  // namespace wb
