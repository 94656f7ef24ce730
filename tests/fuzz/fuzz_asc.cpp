/// @file
/// libFuzzer target of the Vector ASC log reader: see fuzz_log.hpp.

#include "can/asc_log.hpp"
#include "fuzz_log.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return wb::fuzz::read_log<wb::AscReader>(data, size);
}
