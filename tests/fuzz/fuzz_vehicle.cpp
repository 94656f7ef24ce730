/// @file
/// libFuzzer target of the vehicle-file loader (tests/fuzz/library_toml.hpp).

#include "scenarios/scenario_loader.hpp"
#include "tests/fuzz/library_toml.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return wb::fuzz::read_library_toml(data, size, [](wb::TomlTable& root) {
    wb::TomlTable vehicle = root.table("vehicle");
    wb::read_vehicle(vehicle);
    root.finish();
  });
}
