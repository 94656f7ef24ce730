#include "plant/rk4_integrator.hpp"

#include <catch2/catch.hpp>
#include <cmath>

namespace wb {
namespace {

// A falling body, y = [height, vertical speed], with an event at the ground (height falls to 0)
// and one when it is 10 m high; ẏ = [v, −g].
class FallingBody : public OdeSystem {
 public:
  std::size_t state_count() const override { return 2; }
  void calc_derivatives(double, const double* y, double* ydot) const override {
    ydot[0] = y[1];
    ydot[1] = -9.81;
  }
  std::size_t root_count() const override { return 2; }
  void calc_roots(double, const double* y, double* g) const override {
    g[0] = y[0];          // ground
    g[1] = y[0] - 10.0;   // falls through 10 m
  }
};

// ẏ = −y + sin t: y(t) = ce^{−t} + (sin t − cos t)/2.
class Forced : public OdeSystem {
 public:
  std::size_t state_count() const override { return 1; }
  void calc_derivatives(double t, const double* y, double* ydot) const override { ydot[0] = -y[0] + std::sin(t); }
  std::size_t root_count() const override { return 0; }
  void calc_roots(double, const double*, double*) const override {}
};

}  // namespace

TEST_CASE("RK4 converges at fourth order on a forced linear ODE", "[rk4]") {
  // Global error ∝ h⁴: halving h divides it by 16 (within 10 % for these step sizes).
  const Forced system;
  const auto error_at = [&](double h) {
    Rk4Integrator rk4(system);
    double t = 0.0, y = 1.0;
    rk4.advance(t, &y, 10.0, h);
    const double exact = 1.5 * std::exp(-10.0) + 0.5 * (std::sin(10.0) - std::cos(10.0));
    return std::abs(y - exact);
  };
  const double e1 = error_at(0.1), e2 = error_at(0.05);
  CHECK(e1 < 1e-6);
  CHECK(e1 / e2 == Approx(16.0).epsilon(0.1));
}

TEST_CASE("RK4 is exact for a constant acceleration and locates events to their closed-form time", "[rk4]") {
  // Dropped from 20 m: through 10 m at √(2·10/g), at the ground at √(2·20/g).
  const FallingBody body;
  Rk4Integrator rk4(body);
  double t = 0.0;
  double y[2] = {20.0, 0.0};
  AdvanceOutcome first = rk4.advance(t, y, 10.0, 0.01);
  CHECK(first.events == 0b10u);
  CHECK(t == Approx(std::sqrt(20.0 / 9.81)).margin(kEventTimeTolerance));
  CHECK(y[0] <= 10.0);
  CHECK(y[0] == Approx(10.0).margin(1e-8));
  AdvanceOutcome second = rk4.advance(t, y, 10.0, 0.01);
  CHECK(second.events == 0b01u);
  CHECK(t == Approx(std::sqrt(40.0 / 9.81)).margin(kEventTimeTolerance));
  CHECK(y[1] == Approx(-9.81 * t).epsilon(1e-12));
}

TEST_CASE("a root already at or below zero does not fire again", "[rk4]") {
  const FallingBody body;
  Rk4Integrator rk4(body);
  double t = 0.0;
  double y[2] = {5.0, 0.0};  // below 10 m from the start: only the ground fires
  const AdvanceOutcome outcome = rk4.advance(t, y, 10.0, 0.01);
  CHECK(outcome.events == 0b01u);
}

TEST_CASE("advance stops at t_stop without an event and never steps past it", "[rk4]") {
  const FallingBody body;
  Rk4Integrator rk4(body);
  double t = 0.0;
  double y[2] = {1000.0, 0.0};
  const AdvanceOutcome outcome = rk4.advance(t, y, 0.035, 0.01);  // 3 full steps and one of 5 ms
  CHECK(outcome.events == 0u);
  CHECK(t == 0.035);
  CHECK(rk4.steps() == 4);
  CHECK(y[0] == Approx(1000.0 - 0.5 * 9.81 * 0.035 * 0.035).epsilon(1e-14));
}

}  // namespace wb
