#include "core/units.hpp"

#include <catch2/catch.hpp>

#include "core/parameter_check.hpp"

namespace wb {

TEST_CASE("exact_in_units writes the shortest value that converts back exactly", "[units]") {
  // 0.5 m/s is 1.8 km/h; the plain inverse 0.5/kKmhToMps gives 1.7999999999999998.
  CHECK(format_number(exact_in_units(0.5, kKmhToMps)) == "1.8");
  CHECK(exact_in_units(0.5, kKmhToMps) * kKmhToMps == 0.5);
  // Values read from a file come back as the file said them.
  for (const double kmh : {0.072, 1.8, 36.0, 88.5, 0.1}) {
    CAPTURE(kmh);
    const double si = kmh * kKmhToMps;
    CHECK(exact_in_units(si, kKmhToMps) * kKmhToMps == si);
    CHECK(exact_in_units(si, kKmhToMps) == kmh);
  }
  for (const double rpm : {600.0, 1100.0, 1900.0, 1.0}) {
    CAPTURE(rpm);
    CHECK(exact_in_units(rpm * kRpmToRadPerS, kRpmToRadPerS) == rpm);
  }
}

TEST_CASE("exact_in_units keeps exactness where no short decimal exists", "[units]") {
  const double si = 0.1234567890123 * kRpmToRadPerS * 3.0;  // an arbitrary SI value
  const double file = exact_in_units(si, kRpmToRadPerS);
  CHECK(file * kRpmToRadPerS == si);
}

}  // namespace wb
