/// @file
/// libFuzzer target of the candump log reader (both formats): bad input must end in InputError, and
/// a log that reads must decode without trouble.

#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "can/candump_log.hpp"
#include "can/can_decoder.hpp"
#include "core/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  try {
    wb::CanDecoder decoder(wb::message_catalog("j1939_truck"));
    wb::SignalSnapshot snapshot;
    for (const wb::CanFrame& frame : wb::read_candump(in, "fuzz.log")) decoder.decode(frame, snapshot);
  } catch (const wb::InputError&) {
  }
  return 0;
}
