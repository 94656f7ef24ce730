// SpeedFusionFilter: the three-state Kalman filter of [Jia 2023] §3 (estimators/speed_fusion_filter.hpp).

#include <catch2/catch.hpp>
#include <Eigen/Cholesky>
#include <cmath>
#include <limits>

#include "core/error.hpp"
#include "estimators/speed_fusion_filter.hpp"

namespace wb {
namespace {

using F = SpeedFusionFilter;
constexpr double kDt = 0.1;  // CCVS1's period [s]

bool symmetric_positive_definite(const F::Matrix& p) {
  if ((p - p.transpose()).cwiseAbs().maxCoeff() > 1e-15) return false;
  const Eigen::LLT<F::Matrix> llt(p);
  return llt.info() == Eigen::Success;
}

}  // namespace

TEST_CASE("SpeedFusionFilter: defaults are the seed's and bad options throw", "[speed_fusion_filter]") {
  const F::Options o;
  CHECK(o.q == F::Vector(0.0, 0.0, 0.5));  // [Jia 2023] §3, the extraction's reading of the garbled Q
  CHECK(o.r == F::Vector(0.2, 0.2, 0.2));
  CHECK(o.p0 == F::Vector(0.1, 0.1, 0.1));
  F filter(o);
  CHECK_FALSE(filter.initialised());
  CHECK_FALSE(filter.update_speed(1.0));  // nothing before reset()
  F::Options bad = o;
  bad.r(1) = 0.0;
  CHECK_THROWS_AS(F(bad), InputError);
  bad = o;
  bad.q(2) = -1.0;
  CHECK_THROWS_AS(F(bad), InputError);
  bad = o;
  bad.p0(0) = std::nan("");
  CHECK_THROWS_AS(F(bad), InputError);
  bad = o;
  bad.q_accel_random_walk = -0.1;
  CHECK_THROWS_AS(F(bad), InputError);
}

TEST_CASE("SpeedFusionFilter: the prediction is the seed's eq. 9", "[speed_fusion_filter]") {
  F filter{F::Options{}};
  filter.reset(/* speed_mps = */ 10.0, /* accel_mps2 = */ 0.5);
  // With an accelerometer (f33 = 0): p = v·Δt + ½·a·Δt², v += a·Δt, a = u.
  filter.predict(kDt, 0.3);
  CHECK(filter.state()(F::kPosition) == Approx(10.0 * kDt + 0.5 * 0.5 * kDt * kDt).epsilon(1e-14));
  CHECK(filter.speed() == Approx(10.0 + 0.5 * kDt).epsilon(1e-14));
  CHECK(filter.accel() == Approx(0.3).epsilon(1e-14));
  CHECK(filter.covariance()(F::kAccel, F::kAccel) == Approx(0.5).epsilon(1e-14));  // P33⁻ = 0·P33 + Q33
  // Without one the acceleration is held (random walk) and its variance grows by q_accel_random_walk.
  const double p33 = filter.covariance()(F::kAccel, F::kAccel);
  filter.predict(kDt);
  CHECK(filter.accel() == Approx(0.3).epsilon(1e-14));
  CHECK(filter.covariance()(F::kAccel, F::kAccel) == Approx(p33 + 0.01).epsilon(1e-12));
  // A NaN accelerometer sample is not used: the random-walk step instead.
  filter.predict(kDt, std::nan(""));
  CHECK(std::isfinite(filter.accel()));
  CHECK(filter.accel() == Approx(0.3).epsilon(1e-14));
}

TEST_CASE("SpeedFusionFilter: a constant acceleration is recovered from speed alone", "[speed_fusion_filter]") {
  F filter{F::Options{}};
  filter.reset(5.0, 0.0);
  constexpr double a = 0.25;
  double v = 5.0;
  for (int k = 0; k < 600; ++k) {
    const double v_next = v + a * kDt;
    filter.predict(kDt);
    REQUIRE(filter.update_speed(v_next));
    REQUIRE(filter.update_accel((v_next - v) / kDt));
    v = v_next;
    REQUIRE(symmetric_positive_definite(filter.covariance()));
  }
  // Exact measurements of a ramp: the random-walk model's steady state has no bias for constant a.
  CHECK(filter.accel() == Approx(a).margin(1e-9));
  CHECK(filter.speed() == Approx(v).margin(1e-9));
}

TEST_CASE("SpeedFusionFilter: NaN measurements change nothing", "[speed_fusion_filter]") {
  F filter{F::Options{}};
  filter.reset(5.0, 0.1);
  filter.predict(kDt);
  const F::Vector x = filter.state();
  const F::Matrix p = filter.covariance();
  CHECK_FALSE(filter.update_speed(std::nan("")));
  CHECK_FALSE(filter.update_accel(std::numeric_limits<double>::infinity()));
  CHECK(filter.state() == x);
  CHECK(filter.covariance() == p);
  filter.clear();
  CHECK_FALSE(filter.initialised());
}

TEST_CASE("SpeedFusionFilter: a scalar update is the textbook gain", "[speed_fusion_filter]") {
  // From P = diag(0.1): an acceleration measurement z with r = 0.2 moves a by 0.1/(0.1 + 0.2)·(z − a)
  // and leaves P33 = 0.1·0.2/0.3 (hand calculation of eq. 12–13 with H = e_3).
  F filter{F::Options{}};
  filter.reset(0.0, 0.0);
  REQUIRE(filter.update_accel(0.3));
  CHECK(filter.accel() == Approx(0.1).epsilon(1e-14));
  CHECK(filter.covariance()(F::kAccel, F::kAccel) == Approx(0.1 * 0.2 / 0.3).epsilon(1e-14));
  CHECK(filter.speed() == 0.0);  // no cross-covariance yet
}

}  // namespace wb
