#include "estimators/kalman_filter.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "core/error.hpp"

using wb::KalmanFilter;

namespace {

using Scalar1 = Eigen::Matrix<double, 1, 1>;
Scalar1 s1(double x) { return Scalar1::Constant(x); }

}  // namespace

TEST_CASE("KalmanFilter: a scalar random constant follows the closed form", "[kalman_filter]") {
  // x_{k+1} = x_k (F = 1, Q = 0), z_k = x + v_k, v ~ N(0, R). The information adds up, so after k
  // measurements 1/P_k = 1/P0 + k/R, i.e. P_k = P0·R/(R + k·P0), and x̂_k is the information-weighted
  // mean (x0/P0 + Σz/R)·P_k. Both hold exactly; the tolerance is rounding over 1000 updates.
  constexpr double kP0 = 4.0, kR = 0.25, kX0 = 1.0;
  KalmanFilter<1> kf(KalmanFilter<1>::Vector::Constant(kX0), KalmanFilter<1>::Matrix::Constant(kP0));
  double sum_z = 0.0;
  for (int k = 1; k <= 1000; ++k) {
    const double z = 3.0 + 0.5 * std::sin(0.7 * k) + 0.1 * std::cos(2.3 * k);  // any sequence will do
    kf.predict(s1(1.0), s1(0.0));
    const wb::KalmanUpdateResult r = kf.update<1>(s1(z), s1(1.0), s1(kR));
    REQUIRE(r.applied);
    CHECK_FALSE(r.p_lost);
    sum_z += z;
    const double p = kP0 * kR / (kR + k * kP0);
    CHECK(kf.p()(0, 0) == Approx(p).epsilon(1e-12));
    CHECK(kf.x()(0) == Approx((kX0 / kP0 + sum_z / kR) * p).epsilon(1e-12));
  }
  CHECK(kf.p_losses() == 0);
  CHECK(kf.refused_updates() == 0);
}

TEST_CASE("KalmanFilter: a random walk's covariance reaches the Riccati fixed point", "[kalman_filter]") {
  // F = H = 1: P⁻ = P + Q, P = P⁻·R/(P⁻ + R). The fixed point P⁻² − Q·P⁻ − Q·R = 0 gives
  // P⁻ = (Q + √(Q² + 4QR))/2 (the akf mass filter's steady state, with H = a).
  constexpr double kQ = 25.0, kR = 4e6, kH = 0.3;
  KalmanFilter<1> kf(KalmanFilter<1>::Vector::Constant(30000.0), KalmanFilter<1>::Matrix::Constant(2.25e8));
  for (int k = 0; k < 200000; ++k) {
    kf.predict(s1(1.0), s1(kQ));
    kf.update<1>(s1(kH * 30000.0), s1(kH), s1(kR));
  }
  const double r_eff = kR / (kH * kH);  // H = a scales R to R/a² in the state's units
  const double p_minus = 0.5 * (kQ + std::sqrt(kQ * kQ + 4.0 * kQ * r_eff));
  CHECK(kf.p()(0, 0) == Approx(p_minus * r_eff / (p_minus + r_eff)).epsilon(1e-9));
}

TEST_CASE("KalmanFilter: two states, predict and update against a hand calculation", "[kalman_filter]") {
  // Constant velocity, T = 0.5: F = [1 T; 0 1], Q = diag(0.01, 0.04); position measured, R = 0.5.
  using KF = KalmanFilter<2>;
  KF::Matrix p0;
  p0 << 2.0, 0.5, 0.5, 1.0;
  KF kf(KF::Vector(1.0, 2.0), p0);
  KF::Matrix f;
  f << 1.0, 0.5, 0.0, 1.0;
  const KF::Matrix q = KF::Vector(0.01, 0.04).asDiagonal();
  kf.predict(f, q);
  // x⁻ = F·x = [2, 2]. By hand: F·P = [2.25 1.0; 0.5 1.0], (F·P)·Fᵀ = [2.75 1.0; 1.0 1.0], so
  // P⁻ = [2.76 1.0; 1.0 1.04].
  CHECK(kf.x()(0) == Approx(2.0));
  CHECK(kf.x()(1) == Approx(2.0));
  CHECK(kf.p()(0, 0) == Approx(2.76));
  CHECK(kf.p()(0, 1) == Approx(1.0));
  CHECK(kf.p()(1, 1) == Approx(1.04));
  // z = 3: S = 2.76 + 0.5 = 3.26, K = [2.76, 1.0]/3.26, ν = 1
  const Eigen::Matrix<double, 1, 2> h(1.0, 0.0);
  const wb::KalmanUpdateResult r = kf.update<1>(s1(3.0), h, s1(0.5));
  REQUIRE(r.applied);
  CHECK(r.nis == Approx(1.0 / 3.26));
  CHECK(kf.x()(0) == Approx(2.0 + 2.76 / 3.26));
  CHECK(kf.x()(1) == Approx(2.0 + 1.0 / 3.26));
  // Joseph form equals the short form P − K·S·Kᵀ for the optimal gain
  CHECK(kf.p()(0, 0) == Approx(2.76 - 2.76 * 2.76 / 3.26));
  CHECK(kf.p()(0, 1) == Approx(1.0 - 2.76 * 1.0 / 3.26));
  CHECK(kf.p()(1, 0) == kf.p()(0, 1));
  CHECK(kf.p()(1, 1) == Approx(1.04 - 1.0 / 3.26));
}

TEST_CASE("KalmanFilter: the extended update takes the caller's innovation", "[kalman_filter]") {
  // h(x) = x², linearised at x̂ = 2: H = 4; z = 4.5 gives ν = 0.5.
  KalmanFilter<1> a(KalmanFilter<1>::Vector::Constant(2.0), KalmanFilter<1>::Matrix::Constant(1.0));
  KalmanFilter<1> b = a;
  a.update_innovation<1>(s1(0.5), s1(4.0), s1(2.0));
  b.update<1>(s1(0.5 + 4.0 * 2.0), s1(4.0), s1(2.0));  // the linear form with z = ν + H·x̂
  CHECK(a.x()(0) == Approx(b.x()(0)));
  CHECK(a.x()(0) == Approx(2.0 + 4.0 / 18.0 * 0.5));
  CHECK(a.p()(0, 0) == Approx(1.0 - 16.0 / 18.0));
  // the extended time update: x̂ ← f(x̂), P ← F·P·Fᵀ + Q
  REQUIRE(a.predict(KalmanFilter<1>::Vector::Constant(3.0), s1(2.0), s1(0.1)));
  CHECK(a.x()(0) == 3.0);
  CHECK(a.p()(0, 0) == Approx(4.0 * (1.0 - 16.0 / 18.0) + 0.1));
}

TEST_CASE("KalmanFilter: bad input is refused and changes nothing", "[kalman_filter]") {
  KalmanFilter<1> kf(KalmanFilter<1>::Vector::Constant(1.0), KalmanFilter<1>::Matrix::Constant(1.0));
  const double nan = std::nan("");
  CHECK_FALSE(kf.update<1>(s1(nan), s1(1.0), s1(1.0)).applied);
  CHECK_FALSE(kf.update<1>(s1(1.0), s1(std::numeric_limits<double>::infinity()), s1(1.0)).applied);
  CHECK_FALSE(kf.update<1>(s1(1.0), s1(1.0), s1(-2.0)).applied);  // S = 1 − 2 < 0
  CHECK_FALSE(kf.predict(KalmanFilter<1>::Vector::Constant(nan), s1(1.0), s1(0.0)));
  CHECK(kf.refused_updates() == 3);
  CHECK(kf.x()(0) == 1.0);
  CHECK(kf.p()(0, 0) == 1.0);
  // a zero regressor carries no information: K = 0, nothing moves
  const wb::KalmanUpdateResult r = kf.update<1>(s1(5.0), s1(0.0), s1(1.0));
  CHECK(r.applied);
  CHECK(kf.x()(0) == 1.0);
  CHECK(kf.p()(0, 0) == 1.0);
}

TEST_CASE("KalmanFilter: a covariance that loses positive definiteness is reported and repaired", "[kalman_filter]") {
  // R = −0.5 with P = 1: S = 0.5 is positive, K = 2, and the Joseph form gives (1 − 2)²·1 + 4·(−0.5) = −1.
  KalmanFilter<1> kf(KalmanFilter<1>::Vector::Constant(0.0), KalmanFilter<1>::Matrix::Constant(1.0));
  const wb::KalmanUpdateResult r = kf.update<1>(s1(1.0), s1(1.0), s1(-0.5));
  CHECK(r.applied);
  CHECK(r.p_lost);
  CHECK(kf.p_losses() == 1);
  CHECK(kf.p()(0, 0) > 0.0);
}

TEST_CASE("KalmanFilter: an initial covariance that is not positive definite is a programmer error", "[kalman_filter]") {
  using KF = KalmanFilter<2>;
  KF::Matrix p;
  p << 1.0, 2.0, 2.0, 1.0;  // eigenvalues 3 and −1
  CHECK_THROWS_AS(KF(KF::Vector::Zero(), p), wb::InternalError);
  p << 1.0, 0.0, 0.5, 1.0;  // not symmetric
  CHECK_THROWS_AS(KF(KF::Vector::Zero(), p), wb::InternalError);
  CHECK_THROWS_AS(KF(KF::Vector(std::nan(""), 0.0), KF::Matrix::Identity()), wb::InternalError);
}
