#include "estimators/gear_ratio_quantiser.hpp"

#include <catch2/catch.hpp>
#include <cmath>

#include "core/error.hpp"

TEST_CASE("GearRatioQuantiser: the midpoint rule of [Eriksson 2009] §5.2", "[akf][gear_ratio_quantiser]") {
  // The tractor's 12 ratios: each band runs from the midpoint to the next ratio down to the midpoint
  // to the one up; the outer bands mirror their inner half.
  const std::vector<double> ratios = {11.32, 9.16, 7.19, 5.82, 4.63, 3.75, 3.02, 2.44, 1.92, 1.55, 1.24, 1.00};
  const wb::GearRatioQuantiser q(ratios);
  for (std::size_t i = 0; i < ratios.size(); ++i) {
    INFO("gear " << i + 1);
    CHECK(q.quantise(ratios[i]) == static_cast<int>(i) + 1);
    CHECK(q.quantise(ratios[i] * 1.05) == static_cast<int>(i) + 1);  // noise and lag of a few %: still the gear
    CHECK(q.quantise(ratios[i] * 0.95) == static_cast<int>(i) + 1);
  }
  CHECK(q.quantise(0.5 * (9.16 + 7.19)) == 3);         // a midpoint belongs to the gear below it (≤)
  CHECK(q.quantise(0.5 * (9.16 + 7.19) + 1e-9) == 2);
  CHECK(q.quantise(11.32 + 0.5 * (11.32 - 9.16)) == 1);  // first gear's upper edge
  CHECK(q.quantise(11.32 + 0.5 * (11.32 - 9.16) + 1e-6) == 0);  // beyond it: clutch slipping, no gear
  CHECK(q.quantise(1.00 - 0.5 * 0.24 + 1e-6) == 12);
  CHECK(q.quantise(0.8) == 0);
  CHECK(q.quantise(0.0) == 0);
  CHECK(q.quantise(-3.0) == 0);
  CHECK(q.quantise(std::nan("")) == 0);
  CHECK(q.quantise(INFINITY) == 0);
  CHECK_THROWS_AS(wb::GearRatioQuantiser({}), wb::InputError);
  CHECK_THROWS_AS(wb::GearRatioQuantiser({3.0, 3.0}), wb::InputError);
  CHECK_THROWS_AS(wb::GearRatioQuantiser({2.0, 3.0}), wb::InputError);
}
