/// @file
/// libFuzzer target of the candump log reader (both formats): bad input must end in InputError, and
/// a log that reads must decode without trouble in every catalog.

#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "can/candump_log.hpp"
#include "can/can_decoder.hpp"
#include "core/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  try {
    const std::vector<wb::CanFrame> frames = wb::read_candump(in, "fuzz.log");
    for (const std::string& catalog : wb::catalog_names()) {  // every catalog decodes what it reads
      wb::CanDecoder decoder(wb::message_catalog(catalog));
      wb::SignalSnapshot snapshot;
      for (const wb::CanFrame& frame : frames) decoder.decode(frame, snapshot);
    }
  } catch (const wb::InputError&) {
  }
  return 0;
}
