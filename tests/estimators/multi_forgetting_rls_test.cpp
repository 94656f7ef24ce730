#include "estimators/multi_forgetting_rls.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <random>

#include "core/error.hpp"

using Rls2 = wb::MultiForgettingRls<2>;

TEST_CASE("MultiForgettingRls: construction and defaults", "[multi_forgetting_rls]") {
  const Rls2 rls(Rls2::Options{}, Rls2::Vector(1.0, -2.0));
  CHECK(rls.theta()(0) == 1.0);
  CHECK(rls.theta()(1) == -2.0);
  CHECK(rls.p()(0) == 1.0);
  CHECK(rls.update_count() == 0);
  CHECK(rls.predict(Rls2::Vector(2.0, 1.0)) == 0.0);
}

TEST_CASE("MultiForgettingRls: invalid options throw", "[multi_forgetting_rls]") {
  const auto make = [](auto edit) {
    Rls2::Options o;
    edit(o);
    return Rls2(o, Rls2::Vector::Zero());
  };
  CHECK_THROWS_AS(make([](Rls2::Options& o) { o.lambda(0) = 0.0; }), wb::InternalError);
  CHECK_THROWS_AS(make([](Rls2::Options& o) { o.lambda(1) = -0.5; }), wb::InternalError);
  CHECK_THROWS_AS(make([](Rls2::Options& o) { o.lambda(1) = 1.0001; }), wb::InternalError);
  CHECK_THROWS_AS(make([](Rls2::Options& o) { o.lambda(0) = std::nan(""); }), wb::InternalError);
  CHECK_THROWS_AS(make([](Rls2::Options& o) { o.p0(0) = -1.0; }), wb::InternalError);
  CHECK_THROWS_AS(make([](Rls2::Options& o) { o.p0(1) = 0.0; }), wb::InternalError);
  CHECK_THROWS_AS(make([](Rls2::Options& o) { o.p_min(0) = -1e-9; }), wb::InternalError);
  CHECK_THROWS_AS(make([](Rls2::Options& o) { o.p_max(0) = 0.5; }), wb::InternalError);  // p0 = 1 > p_max
  CHECK_THROWS_AS(make([](Rls2::Options& o) { o.theta_min(1) = 1.0; o.theta_max(1) = 0.0; }), wb::InternalError);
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
    CHECK(rls.p()(0) <= 2.0);
    CHECK(rls.p()(0) > 0.0);
    CHECK(rls.p()(1) >= 0.01);
  }
  CHECK(rls.p()(0) == 2.0);
  CHECK(rls.p_clamp_count(0) > 0);
  // strong excitation of parameter 1 drives P1 towards (1-λ)/φ² = 0.05/100 < p_min
  for (int k = 0; k < 100; ++k) rls.update(Rls2::Vector(0.0, 10.0), 3.0);
  CHECK(rls.p()(1) == 0.01);
  CHECK(rls.p_clamp_count(1) > 0);
  CHECK(rls.p_loss_count(0) == 0);
  CHECK(rls.p_loss_count(1) == 0);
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
