#pragma once
/// @file
/// Writes the J1939 catalog as a Vector DBC ([DBC], docs/references.md), so that CANalyzer,
/// SavvyCAN, cantools and canmatrix decode our logs: extended ids carry bit 31 (id | 0x80000000),
/// signals are Intel unsigned fields, each message has GenMsgCycleTime and VFrameFormat = J1939PG,
/// each signal its SPN as a comment and an attribute, and 2-bit states a VAL_ table.

#include <ostream>

namespace wb {

/// Writes the catalog (j1939_messages()) as a DBC file to out.
void write_dbc(std::ostream& out);

}  // namespace wb
