#pragma once
/// @file
/// What the TOML fuzz targets share: the input parsed as if it were a file of the shipped library (so
/// "vehicles/...", "cycles/..." and "truck_udds_hdv.toml" resolve), handed to one loader, with
/// InputError as the expected answer to bad input. Anything else (an InternalError, a crash, a
/// sanitizer report, a hang) is a finding.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "core/error.hpp"
#include "scenarios/toml_reader.hpp"

namespace wb::fuzz {

template <typename Loader>
int read_library_toml(const std::uint8_t* data, std::size_t size, Loader&& load) {
  const std::string path = std::string(WB_SOURCE_LIBRARY_DIR) + "/fuzz_input.toml";
  try {
    const toml::table doc = parse_toml_text(std::string_view(reinterpret_cast<const char*>(data), size), path);
    TomlTable root(doc, path, "");
    load(root);
  } catch (const InputError&) {
  }
  return 0;
}

}  // namespace wb::fuzz
