#include "estimators/trimmed_mean.hpp"

#include <catch2/catch.hpp>
#include <cmath>

#include "core/error.hpp"

using wb::TrimmedMean;

TEST_CASE("TrimmedMean: construction and invalid parameters", "[trimmed_mean]") {
  const TrimmedMean m(15);
  CHECK(m.capacity() == 15);
  CHECK(m.size() == 0);
  CHECK_FALSE(m.full());
  CHECK(std::isnan(m.mean()));
  CHECK(std::isnan(m.variance()));
  CHECK_THROWS_AS(TrimmedMean(2), wb::InputError);
}

TEST_CASE("TrimmedMean: the thesis's 15 with the largest and smallest dropped", "[trimmed_mean]") {
  TrimmedMean m(15);
  // 1..15: without 1 and 15 the mean of 2..14 is 8; its sample variance is 13·14/12 = 15.1667, so
  // the variance of the mean is 15.1667/13 = 1.1667.
  for (int i = 1; i <= 15; ++i) m.push(i);
  CHECK(m.full());
  CHECK(m.mean() == Approx(8.0));
  CHECK(m.variance() == Approx((13.0 * 14.0 / 12.0) / 13.0));
  // An outlier replaces the oldest (1): 2..15 and 1000; trimmed: 3..15, mean 9.
  m.push(1000.0);
  CHECK(m.size() == 15);
  CHECK(m.mean() == Approx(9.0));
  // Non-finite values are not estimates.
  m.push(std::nan(""));
  m.push(INFINITY);
  CHECK(m.mean() == Approx(9.0));
}

TEST_CASE("TrimmedMean: partial windows and ties", "[trimmed_mean]") {
  TrimmedMean m(5);
  m.push(4.0);
  m.push(10.0);
  CHECK(std::isnan(m.mean()));  // two values: nothing left after trimming
  m.push(7.0);
  CHECK(m.mean() == Approx(7.0));
  CHECK(std::isnan(m.variance()));
  m.push(7.0);
  CHECK(m.mean() == Approx(7.0));
  CHECK(m.variance() == Approx(0.0).margin(1e-15));
  m.clear();
  for (int i = 0; i < 5; ++i) m.push(2.5);
  CHECK(m.mean() == Approx(2.5));
  CHECK(m.variance() == Approx(0.0).margin(1e-15));
}
