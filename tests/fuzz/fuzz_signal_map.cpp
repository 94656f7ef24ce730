/// @file
/// libFuzzer target of the replay map file (tests/fuzz/library_toml.hpp): a map that reads is then
/// laid on the truck's catalog, as a replay of its DBC would.

#include "can/message_catalog.hpp"
#include "scenarios/replay.hpp"
#include "tests/fuzz/library_toml.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return wb::fuzz::read_library_toml(data, size, [](wb::TomlTable& root) {
    const wb::SignalMap map = wb::read_signal_map(root);
    wb::DecoderOptions decoder;
    wb::mapped_catalog(wb::message_catalog("j1939_truck"), map, decoder);
  });
}
