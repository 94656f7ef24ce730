#pragma once
/// @file
/// Writes a message catalog as a Vector DBC ([DBC], docs/references.md), so that CANalyzer,
/// SavvyCAN, cantools and canmatrix decode our logs: extended ids carry bit 31 (id | 0x80000000),
/// signals are Intel fields (signed ones `@1-`), each message has GenMsgCycleTime and VFrameFormat
/// (J1939PG for a J1939 catalog, StandardCAN otherwise), each J1939 signal its SPN as a comment and
/// an attribute. Value tables (VAL_): a state signal names its states; every J1939 signal names its
/// error and not-available raw codes (0xFE/0xFF, 0xFEFF/0xFFFF, a 2-bit state's 2/3), so that tools
/// show them as such rather than as a speed of 255.99 km/h. The physical [min|max] of a J1939 signal
/// stops at its valid maximum (0xFA.., J1939-71 §5.1.4), so the reserved codes and the rest of
/// the error and not-available ranges (0xFE00..0xFEFF) lie outside it.

#include <ostream>

#include "can/message_catalog.hpp"

namespace wb {

/// Writes `catalog` as a DBC file to out.
void write_dbc(std::ostream& out, const MessageCatalog& catalog);

}  // namespace wb
