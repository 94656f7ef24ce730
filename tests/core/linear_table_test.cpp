#include "core/linear_table.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <vector>

#include "core/error.hpp"

namespace wb {
namespace {

using V = std::vector<double>;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace

TEST_CASE("a table returns its values at the breakpoints", "[linear_table]") {
  const LinearTable table(V{0.0, 10.0, 20.0, 25.0}, V{1.0, 3.0, -1.0, -1.0});
  // Exact: at a breakpoint the weight is 0 or the end is returned as stored.
  CHECK(table(0.0) == 1.0);
  CHECK(table(10.0) == 3.0);
  CHECK(table(20.0) == -1.0);
  CHECK(table(25.0) == -1.0);
  CHECK(table.x() == V{0.0, 10.0, 20.0, 25.0});
  CHECK(table.y() == V{1.0, 3.0, -1.0, -1.0});
}

TEST_CASE("a table interpolates linearly between breakpoints", "[linear_table]") {
  const LinearTable table(V{0.0, 10.0, 20.0}, V{1.0, 3.0, -1.0});
  // Hand calculation: y = y_i + (x − x_i)/(x_i+1 − x_i)·(y_i+1 − y_i); tolerance 1e-12 (rounding).
  CHECK(table(5.0) == Approx(2.0).margin(1e-12));
  CHECK(table(2.5) == Approx(1.5).margin(1e-12));
  CHECK(table(15.0) == Approx(1.0).margin(1e-12));
  CHECK(table(17.5) == Approx(0.0).margin(1e-12));
  CHECK(table(std::nextafter(10.0, 0.0)) == Approx(3.0).margin(1e-12));
  CHECK(table(std::nextafter(10.0, 20.0)) == Approx(3.0).margin(1e-12));
}

TEST_CASE("a table is flat beyond its ends", "[linear_table]") {
  const LinearTable table(V{-5.0, 5.0}, V{2.0, 4.0});
  CHECK(table(-5.0001) == 2.0);
  CHECK(table(-1e9) == 2.0);
  CHECK(table(-kInf) == 2.0);
  CHECK(table(5.0001) == 4.0);
  CHECK(table(1e9) == 4.0);
  CHECK(table(kInf) == 4.0);
}

TEST_CASE("a single-point table is constant", "[linear_table]") {
  const LinearTable table(V{3.0}, V{-0.25});
  for (const double x : {-1e6, 0.0, 2.999, 3.0, 3.001, 1e6}) {
    CAPTURE(x);
    CHECK(table(x) == -0.25);
  }
}

TEST_CASE("invalid tables throw InternalError", "[linear_table]") {
  CHECK_THROWS_AS(LinearTable(V{}, V{}), InternalError);
  CHECK_THROWS_AS(LinearTable(V{0.0, 1.0}, V{1.0}), InternalError);        // sizes differ
  CHECK_THROWS_AS(LinearTable(V{0.0, 1.0, 1.0}, V{1.0, 2.0, 3.0}), InternalError);  // repeated x
  CHECK_THROWS_AS(LinearTable(V{0.0, 2.0, 1.0}, V{1.0, 2.0, 3.0}), InternalError);  // decreasing x
  CHECK_THROWS_AS(LinearTable(V{0.0, kNaN}, V{1.0, 2.0}), InternalError);
  CHECK_THROWS_AS(LinearTable(V{kNaN}, V{1.0}), InternalError);
  CHECK_THROWS_AS(LinearTable(V{0.0, 1.0}, V{kNaN, 2.0}), InternalError);
  CHECK_THROWS_AS(LinearTable(V{0.0, kInf}, V{1.0, 2.0}), InternalError);
  CHECK_THROWS_AS(LinearTable(V{0.0, 1.0}, V{1.0, -kInf}), InternalError);
  CHECK_THROWS_WITH(LinearTable(V{0.0, 0.0}, V{1.0, 2.0}), Catch::Contains("increase strictly"));
}

// A NaN abscissa passes both end tests, std::upper_bound returns end() and the interpolation reads
// x_[n] and y_[n], one past the end (undefined behaviour; AddressSanitizer reports a heap read).
// It should return NaN (or y at an end) without reading out of bounds.
TEST_CASE("a NaN abscissa gives NaN without reading past the table", "[linear_table]") {
  const LinearTable table(V{0.0, 10.0}, V{1.0, 3.0});
  CHECK(std::isnan(table(kNaN)));
}

}  // namespace wb
