/// @file
/// libFuzzer target of the regression baseline reader (montecarlo/regression_check.hpp): any input
/// is read or refused with InputError; nothing else may escape.

#include <cstdint>
#include <string>

#include "core/error.hpp"
#include "montecarlo/regression_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    wb::parse_baseline(std::string(reinterpret_cast<const char*>(data), size), "baseline.json");
  } catch (const wb::InputError&) {
  }
  return 0;
}
