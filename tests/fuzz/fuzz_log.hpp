#pragma once
/// @file
/// What every log reader's fuzz target checks: whatever the input, reading never fails, every frame
/// it returns is one a bus could carry (a time >= 0 that never goes back, an identifier within its
/// bits, at most 8 bytes), and every catalog decodes the frames without trouble.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string>

#include "can/can_decoder.hpp"
#include "can/log_reader.hpp"

namespace wb::fuzz {

template <class Reader>
int read_log(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  Reader reader(in, "fuzz.log");
  CanFrame frame;
  double last = 0.0;
  while (reader.next(frame)) {
    const bool valid = std::isfinite(frame.t_s) && frame.t_s >= last && frame.dlc <= 8 &&
                       frame.id <= (frame.extended ? 0x1FFFFFFFu : 0x7FFu);
    if (!valid) std::abort();
    last = frame.t_s;
    for (const std::string& catalog : catalog_names()) {
      CanDecoder decoder(message_catalog(catalog));
      SignalSnapshot snapshot(message_catalog(catalog).signals().size());
      decoder.decode(frame, snapshot);
    }
  }
  if (reader.bad_lines().size() > LogReader::kMaxKeptBadLines || reader.bad_lines().size() > reader.skipped_lines()) std::abort();
  return 0;
}

}  // namespace wb::fuzz
