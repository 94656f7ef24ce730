/// @file
/// libFuzzer target of a replay's grade reference reader: bad input must end in InputError, and an
/// accepted reference answers every time without crashing, NaN outside its rows.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "core/error.hpp"
#include "scenarios/grade_reference.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
    const wb::GradeReference r = wb::GradeReference::parse(in, "fuzz.csv");
    const double span = r.end_s() - r.start_s();
    for (int i = -2; i <= 10; ++i) {  // forward through the rows and past both ends, then back
      const double g = r.grade_rad_at(r.start_s() + span * i / 8.0);
      if (!std::isnan(g) && std::abs(g) > 0.786) __builtin_trap();  // atan(1) = 0.785...
    }
    (void)r.grade_rad_at(r.start_s());
  } catch (const wb::InputError&) {
  }
  return 0;
}
