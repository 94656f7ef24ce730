/// @file
/// libFuzzer target of the study loader (tests/fuzz/library_toml.hpp).

#include "montecarlo/study.hpp"
#include "tests/fuzz/library_toml.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return wb::fuzz::read_library_toml(data, size, [](wb::TomlTable& root) { wb::plan_runs(wb::read_study(root)); });
}
