#pragma once
/// @file
/// Writes a message catalog as a Vector DBC ([DBC], docs/references.md), so that CANalyzer,
/// SavvyCAN, cantools and canmatrix decode our logs: extended ids carry bit 31 (id | 0x80000000),
/// signals are Intel fields (signed ones `@1-`), each message has GenMsgCycleTime and VFrameFormat
/// (J1939PG for a J1939 catalog, StandardCAN otherwise), each J1939 signal its SPN as a comment and
/// an attribute, and state signals a VAL_ table (with the J1939 error and not-available codes where
/// they have them).

#include <ostream>

#include "can/message_catalog.hpp"

namespace wb {

/// Writes `catalog` as a DBC file to out.
void write_dbc(std::ostream& out, const MessageCatalog& catalog);

}  // namespace wb
