/// @file
/// libFuzzer target of the drive-cycle CSV reader: bad input must end in InputError.

#include <cstddef>
#include <cstdint>
#include <string>

#include "core/error.hpp"
#include "drivers/drive_cycle.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const wb::DriveCycle cycle = wb::DriveCycle::parse_csv(std::string(reinterpret_cast<const char*>(data), size), "fuzz.csv");
    (void)cycle.distance_m(cycle.duration_s());
  } catch (const wb::InputError&) {
  }
  return 0;
}
