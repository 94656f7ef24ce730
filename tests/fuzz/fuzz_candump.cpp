/// @file
/// libFuzzer target of the candump log reader (both formats): see fuzz_log.hpp.

#include "can/candump_log.hpp"
#include "fuzz_log.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return wb::fuzz::read_log<wb::CandumpReader>(data, size);
}
