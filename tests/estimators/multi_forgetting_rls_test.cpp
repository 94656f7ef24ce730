#include "estimators/multi_forgetting_rls.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <random>

#include <Eigen/Cholesky>

#include "core/error.hpp"

using Rls1 = wb::MultiForgettingRls<1>;
using Rls2 = wb::MultiForgettingRls<2>;

namespace {

bool positive_definite(const Rls2::Matrix& p) {
  const Eigen::LDLT<Rls2::Matrix> ldlt(p);
  return p.allFinite() && p == p.transpose() && ldlt.info() == Eigen::Success &&
         (ldlt.vectorD().array() > 0.0).all();
}

}  // namespace

TEST_CASE("MultiForgettingRls: construction and defaults", "[multi_forgetting_rls]") {
  const Rls2 rls(Rls2::Options{}, Rls2::Vector(1.0, -2.0));
  CHECK(rls.theta()(0) == 1.0);
  CHECK(rls.theta()(1) == -2.0);
  CHECK(rls.p()(0, 0) == 1.0);
  CHECK(rls.p()(0, 1) == 0.0);
  CHECK(rls.update_count() == 0);
  CHECK(rls.predict(Rls2::Vector(2.0, 1.0)) == 0.0);
}

TEST_CASE("MultiForgettingRls: invalid options throw", "[multi_forgetting_rls]") {
  const auto make = [](auto edit) {
    Rls2::Options o;
    edit(o);
    return Rls2(o, Rls2::Vector::Zero());
  };
  CHECK_THROWS_AS(make([](Rls2::Options& o) { o.lambda(0) = 0.0; }), wb::InputError);
  CHECK_THROWS_AS(make([](Rls2::Options& o) { o.lambda(1) = -0.5; }), wb::InputError);
  CHECK_THROWS_AS(make([](Rls2::Options& o) { o.lambda(1) = 1.0001; }), wb::InputError);
  CHECK_THROWS_AS(make([](Rls2::Options& o) { o.lambda(0) = std::nan(""); }), wb::InputError);
  CHECK_THROWS_AS(make([](Rls2::Options& o) { o.p0(0) = -1.0; }), wb::InputError);
  CHECK_THROWS_AS(make([](Rls2::Options& o) { o.p0(1) = 0.0; }), wb::InputError);
  CHECK_THROWS_AS(make([](Rls2::Options& o) { o.p_min(0) = -1e-9; }), wb::InputError);
  CHECK_THROWS_AS(make([](Rls2::Options& o) { o.p_max(0) = 0.5; }), wb::InputError);  // p0 = 1 > p_max
  CHECK_THROWS_AS(make([](Rls2::Options& o) { o.theta_min(1) = 1.0; o.theta_max(1) = 0.0; }), wb::InputError);
  CHECK_NOTHROW(make([](Rls2::Options& o) { o.lambda(0) = 1.0; o.lambda(1) = 0.01; }));
  CHECK_THROWS_AS(Rls2(Rls2::Options{}, Rls2::Vector(std::nan(""), 0.0)), wb::InternalError);
}

TEST_CASE("MultiForgettingRls: noise-free linear model is recovered", "[multi_forgetting_rls]") {
  // y = φᵀθ with persistently exciting random φ: the decoupled MFF update has the true θ as its
  // only fixed point and, with λ < 1, converges to it geometrically.
  Rls2::Options o;
  o.lambda = Rls2::Vector(0.98, 0.95);
  o.p0 = Rls2::Vector(10.0, 10.0);
  Rls2 rls(o, Rls2::Vector::Zero());
  const Rls2::Vector theta(2.5, -0.75);
  std::mt19937_64 rng(42);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int k = 0; k < 3000; ++k) {
    const Rls2::Vector phi(n(rng), 1.0 + 0.3 * n(rng));
    rls.update(phi, phi.dot(theta));
  }
  CHECK(std::abs(rls.theta()(0) - theta(0)) < 1e-9 * std::abs(theta(0)));
  CHECK(std::abs(rls.theta()(1) - theta(1)) < 1e-9 * std::abs(theta(1)));
  CHECK(rls.update_count() == 3000);
}

TEST_CASE("MultiForgettingRls: a fast factor tracks a step, the slow parameter stays", "[multi_forgetting_rls]") {
  Rls2::Options o;
  o.lambda = Rls2::Vector(0.999, 0.9);
  o.p0 = Rls2::Vector(1.0, 1.0);
  Rls2 rls(o, Rls2::Vector::Zero());
  Rls2::Vector theta(1.5, 0.2);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  const auto run = [&](int steps) {
    for (int k = 0; k < steps; ++k) {
      const Rls2::Vector phi(n(rng), 1.0);
      rls.update(phi, phi.dot(theta));
    }
  };
  run(8000);  // decoupled start-up from θ = 0, then forgetting at (1 − 0.999) per step
  REQUIRE(rls.theta()(0) == Approx(1.5).epsilon(1e-6));
  theta(1) = 0.6;  // step in the fast parameter
  run(200);        // 200 samples = 20 time constants of λ = 0.9
  // Both parameters see the step's error until θ1 has caught up, so θ0 is disturbed a little
  // (k0 ≈ (1 − 0.999)·φ0 per step over ~10 steps): "stays" means within 1 %.
  CHECK(rls.theta()(1) == Approx(0.6).epsilon(1e-2));
  CHECK(rls.theta()(0) == Approx(1.5).epsilon(1e-2));
}

TEST_CASE("MultiForgettingRls: P stays within its clamps and clamps are counted", "[multi_forgetting_rls]") {
  Rls2::Options o;
  o.lambda = Rls2::Vector(0.95, 0.95);
  o.p0 = Rls2::Vector(1.0, 1.0);
  o.p_min = Rls2::Vector(0.01, 0.01);
  o.p_max = Rls2::Vector(2.0, 2.0);
  Rls2 rls(o, Rls2::Vector::Zero());
  // no excitation of parameter 0: P0 winds up as λ^-n until the clamp holds it
  for (int k = 0; k < 100; ++k) {
    rls.update(Rls2::Vector(0.0, 1.0), 0.3);
    CHECK(rls.p()(0, 0) <= 2.0);
    CHECK(rls.p()(0, 0) > 0.0);
    CHECK(rls.p()(1, 1) >= 0.01);
  }
  CHECK(rls.p()(0, 0) == 2.0);
  CHECK(rls.p_clamp_count(0) > 0);
  // strong excitation of parameter 1 drives P1 towards (1-λ)/φ² = 0.05/100 < p_min
  for (int k = 0; k < 100; ++k) rls.update(Rls2::Vector(0.0, 10.0), 3.0);
  CHECK(rls.p()(1, 1) == 0.01);
  CHECK(rls.p_clamp_count(1) > 0);
  CHECK(rls.p_loss_count() == 0);
}

TEST_CASE("MultiForgettingRls: projection and rejected input", "[multi_forgetting_rls]") {
  Rls2::Options o;
  o.theta_min = Rls2::Vector(0.0, -1.0);
  o.theta_max = Rls2::Vector(1.0, 1.0);
  Rls2 rls(o, Rls2::Vector(5.0, 0.0));  // projected at construction
  CHECK(rls.theta()(0) == 1.0);
  const auto r = rls.update(Rls2::Vector(1.0, 0.0), 10.0);
  CHECK(rls.theta()(0) == 1.0);
  CHECK((r.projected & 1u) != 0);
  CHECK(rls.projection_count(0) == 1);
  const Rls2::Vector before = rls.theta();
  const auto bad = rls.update(Rls2::Vector(std::nan(""), 1.0), 1.0);
  CHECK(std::isnan(bad.error));
  CHECK(rls.theta() == before);
  CHECK(rls.rejected_count() == 1);
  rls.update(Rls2::Vector(1.0, 1.0), std::numeric_limits<double>::infinity());
  CHECK(rls.theta() == before);
  CHECK(rls.rejected_count() == 2);
}

TEST_CASE("MultiForgettingRls: N = 1 is the textbook exponential-forgetting RLS", "[multi_forgetting_rls]") {
  // k = Pφ/(λ + φ²P), θ += k·e, P = (P − kφP)/λ, step by step (hand recursion).
  Rls1::Options o;
  o.lambda(0) = 0.97;
  o.p0(0) = 5.0;
  Rls1 rls(o, Rls1::Vector(0.0));
  double theta = 0.0, p = 5.0;
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int k = 0; k < 500; ++k) {
    const double phi = 1.0 + n(rng), y = 2.0 * phi + 0.1 * n(rng);
    const double gain = p * phi / (0.97 + phi * phi * p);
    theta += gain * (y - phi * theta);
    p = (p - gain * phi * p) / 0.97;
    rls.update(Rls1::Vector(phi), y);
    REQUIRE(rls.theta()(0) == Approx(theta).epsilon(1e-12));
    REQUIRE(rls.p()(0, 0) == Approx(p).epsilon(1e-12));
  }
}

TEST_CASE("MultiForgettingRls: the slow parameter learns from the variation the fast one cannot absorb",
          "[multi_forgetting_rls]") {
  // φ1 = 10 + 0.5·n (mostly constant, like the drive force), φ2 = 1 (the grade term), λ = (0.999,
  // 0.95). The constant part of φ1 tells nothing that θ2 could not explain. The decoupled form's
  // P1 shrinks with E[φ1²] = 100.25 instead of var(φ1) = 0.25, so its error decays like n^−0.0025:
  // after 10 000 steps it would still be 98 % of the start. The joint form converges geometrically
  // (about λ1 per step once P has settled: 0.999^10000 = 5e-5).
  Rls2::Options o;
  o.lambda = Rls2::Vector(0.999, 0.95);
  o.p0 = Rls2::Vector(1.0, 1.0);
  const Rls2::Vector theta(1.0, -3.0);
  Rls2 rls(o, Rls2::Vector(0.7, 0.0));  // 30 % off
  std::mt19937_64 rng(11);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int k = 0; k < 10000; ++k) {
    const Rls2::Vector phi(10.0 + 0.5 * n(rng), 1.0);
    rls.update(phi, phi.dot(theta));
  }
  CHECK(rls.theta()(0) == Approx(theta(0)).epsilon(1e-4));
  CHECK(rls.theta()(1) == Approx(theta(1)).epsilon(1e-4));
  // steady state: P11 ≈ (1 − λ1)/var(φ1), not (1 − λ1)/E[φ1²] (400× smaller); θ1 and θ2 are
  // anti-correlated, since the constant part measures the combination 10·θ1 + θ2
  CHECK(rls.p()(0, 0) == Approx(0.001 / 0.25).epsilon(0.3));
  CHECK(rls.p()(0, 1) < 0.0);
}

TEST_CASE("MultiForgettingRls: P stays symmetric positive definite; clamps keep the correlation",
          "[multi_forgetting_rls]") {
  // Ill-conditioned input (nearly collinear regressors of very different scale, λ = 1 on one,
  // strong forgetting on the other) with clamps active: P must stay SPD after every update, and
  // any repair must be reported.
  Rls2::Options o;
  o.lambda = Rls2::Vector(1.0, 0.5);
  o.p0 = Rls2::Vector(1e6, 1e-6);
  o.p_min = Rls2::Vector(1e-12, 1e-9);
  o.p_max = Rls2::Vector(1e6, 1e-6);
  Rls2 rls(o, Rls2::Vector::Zero());
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  std::uint64_t lost = 0;
  for (int k = 0; k < 20000; ++k) {
    const double a = 1e3 * (1.0 + 1e-9 * n(rng));
    const auto r = rls.update(Rls2::Vector(a, 1e6 + n(rng)), n(rng));
    if (r.p_lost) ++lost;
    REQUIRE(positive_definite(rls.p()));
    REQUIRE(rls.theta().allFinite());
    REQUIRE(rls.p()(0, 0) >= 1e-12);
    REQUIRE(rls.p()(1, 1) <= 1e-6);
  }
  CHECK(rls.p_loss_count() == lost);
  CHECK(rls.p_clamp_count(1) > 0);

  // Overflow (P·φ beyond the double range): a loss, reported and repaired; θ̂ untouched.
  Rls2::Options big;
  big.p0 = Rls2::Vector(1e300, 1.0);
  Rls2 huge(big, Rls2::Vector(0.5, 0.5));
  const auto overflow = huge.update(Rls2::Vector(1e10, 1.0), 1.0);
  CHECK(overflow.p_lost);
  CHECK(huge.p_loss_count() == 1);
  CHECK(huge.theta() == Rls2::Vector(0.5, 0.5));
  CHECK(positive_definite(huge.p()));

  // A clamp scales row and column: the correlation is what it would have been without the clamp.
  // One update with φ = (1, 1) correlates the parameters, then φ = 0: only the 1/λ time updates
  // act, which grow the diagonal above the clamp.
  Rls2::Options c;
  c.lambda = Rls2::Vector(0.9, 0.8);
  c.p_max = Rls2::Vector(1.0, 1.0);
  Rls2 clamped(c, Rls2::Vector::Zero());
  Rls2::Options u = c;
  u.p_max = Rls2::Vector::Constant(std::numeric_limits<double>::infinity());
  Rls2 free(u, Rls2::Vector::Zero());
  const auto rho = [](const Rls2& r) { return r.p()(0, 1) / std::sqrt(r.p()(0, 0) * r.p()(1, 1)); };
  clamped.update(Rls2::Vector(1.0, 1.0), 0.0);
  free.update(Rls2::Vector(1.0, 1.0), 0.0);
  REQUIRE(rho(free) < -0.1);
  for (int k = 0; k < 5; ++k) {
    clamped.update(Rls2::Vector::Zero(), 0.0);
    free.update(Rls2::Vector::Zero(), 0.0);
  }
  REQUIRE(free.p()(0, 0) > 1.0);
  CHECK(clamped.p()(0, 0) == 1.0);
  CHECK(clamped.p()(1, 1) == 1.0);
  CHECK(clamped.p_clamp_count(0) > 0);
  CHECK(rho(clamped) == Approx(rho(free)).epsilon(1e-12));
  CHECK(positive_definite(clamped.p()));
}
