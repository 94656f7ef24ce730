/// @file
/// libFuzzer target of the DBC reader: whatever the input, reading ends in a catalog or an
/// InputError, never a crash or a broken invariant (InternalError escapes and libFuzzer reports
/// it); a catalog that reads decodes synthetic frames of every message (all zeros, all ones, a
/// pattern, every DLC) into a signal table without trouble.

#include <array>
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "can/dbc_reader.hpp"
#include "can/signal_table.hpp"
#include "core/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  try {
    const wb::MessageCatalog catalog = wb::read_dbc(in, "fuzz.dbc");
    wb::SignalTable table(catalog, {}, wb::SignalTable::kAnySource, "fuzz.dbc");
    const std::array<std::array<std::uint8_t, 8>, 3> payloads = {
        std::array<std::uint8_t, 8>{}, {0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF}, {0x01, 0x80, 0x7F, 0xFE, 0x02, 0x40, 0xFB, 0x11}};
    for (const wb::MessageSpec& m : catalog.messages()) {
      for (const auto& payload : payloads) {
        for (std::uint8_t dlc = 0; dlc <= 8; ++dlc) {
          wb::CanFrame frame;
          frame.id = m.can_id;
          frame.extended = m.extended;
          frame.dlc = dlc;
          frame.data = payload;
          if (table.decode(frame)) (void)table.row();
        }
      }
    }
  } catch (const wb::InputError&) {
    // the reader refused the input with a message: what it must do
  }
  return 0;
}
