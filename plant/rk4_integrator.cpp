#include "plant/rk4_integrator.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace wb {
namespace {

// A span this much shorter than a step is not worth a step: it is taken as reached.
constexpr double kNegligibleSpanS = 1e-12;
constexpr int kMaxLocateIterations = 100;

}  // namespace

Rk4Integrator::Rk4Integrator(const OdeSystem& system) : system_(system) {
  WB_CHECK(system.state_count() <= kMaxStates, "more states than the integrator holds");
  WB_CHECK(system.root_count() <= kMaxRoots, "more root functions than the integrator holds");
}

void Rk4Integrator::step(double t, const double* y, double h, double* y_out) const {
  const std::size_t n = system_.state_count();
  std::array<double, kMaxStates> k1, k2, k3, k4, tmp;
  system_.calc_derivatives(t, y, k1.data());
  for (std::size_t i = 0; i < n; ++i) tmp[i] = y[i] + 0.5 * h * k1[i];
  system_.calc_derivatives(t + 0.5 * h, tmp.data(), k2.data());
  for (std::size_t i = 0; i < n; ++i) tmp[i] = y[i] + 0.5 * h * k2[i];
  system_.calc_derivatives(t + 0.5 * h, tmp.data(), k3.data());
  for (std::size_t i = 0; i < n; ++i) tmp[i] = y[i] + h * k3[i];
  system_.calc_derivatives(t + h, tmp.data(), k4.data());
  for (std::size_t i = 0; i < n; ++i) y_out[i] = y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
  rhs_evaluations_ += 4;
}

double Rk4Integrator::root_after(double t, const double* y, double tau, std::size_t root) const {
  std::array<double, kMaxStates> y_tau;
  std::array<double, kMaxRoots> g;
  step(t, y, tau, y_tau.data());
  system_.calc_roots(t + tau, y_tau.data(), g.data());
  return g[root];
}

double Rk4Integrator::locate(double t, const double* y, double h, std::size_t root, double g0, double g1) const {
  // Illinois: regula falsi that halves the stale end's value, so both ends move and it converges
  // superlinearly; [lo, hi] always brackets the crossing, g(lo) > 0 ≥ g(hi).
  double lo = 0.0, hi = h, g_lo = g0, g_hi = g1;
  int stale = 0;
  for (int i = 0; i < kMaxLocateIterations && hi - lo > kEventTimeTolerance; ++i) {
    double tau = lo + (hi - lo) * g_lo / (g_lo - g_hi);
    tau = std::clamp(tau, lo + 0.01 * (hi - lo), hi - 0.01 * (hi - lo));
    const double g = root_after(t, y, tau, root);
    if (g > 0.0) {
      lo = tau;
      g_lo = g;
      if (stale == -1) g_hi *= 0.5;
      stale = -1;
    } else {
      hi = tau;
      g_hi = g;
      if (stale == 1) g_lo *= 0.5;
      stale = 1;
    }
  }
  return hi;
}

AdvanceOutcome Rk4Integrator::advance(double& t, double* y, double t_stop, double h_max) {
  WB_CHECK(h_max > 0.0, "the step must be positive");
  const std::size_t n = system_.state_count();
  const std::size_t m = system_.root_count();
  std::array<double, kMaxRoots> g0{}, g1{};
  std::array<double, kMaxStates> y1;
  if (m > 0) system_.calc_roots(t, y, g0.data());
  AdvanceOutcome outcome;
  while (t_stop - t > kNegligibleSpanS) {
    const double h = std::min(h_max, t_stop - t);
    step(t, y, h, y1.data());
    ++steps_;
    if (m > 0) system_.calc_roots(t + h, y1.data(), g1.data());
    // The earliest root that fell through 0 over this step, located within it.
    double first_tau = h;
    for (std::size_t i = 0; i < m; ++i) {
      if (g0[i] > 0.0 && g1[i] <= 0.0) first_tau = std::min(first_tau, locate(t, y, h, i, g0[i], g1[i]));
    }
    if (first_tau < h) step(t, y, first_tau, y1.data());
    const double t1 = first_tau < h ? t + first_tau : t + h;
    if (m > 0 && first_tau < h) system_.calc_roots(t1, y1.data(), g1.data());
    for (std::size_t i = 0; i < m; ++i) {
      if (g0[i] > 0.0 && g1[i] <= 0.0) outcome.events |= 1u << i;
    }
    std::copy(y1.begin(), y1.begin() + static_cast<std::ptrdiff_t>(n), y);
    t = t1;
    if (outcome.events != 0) return outcome;
    g0 = g1;
  }
  t = std::max(t, t_stop);  // a span shorter than kNegligibleSpanS is stepped over
  return outcome;
}

double mode_step_rate(double k, double c) {
  const double discriminant = 0.25 * c * c - k;
  return discriminant <= 0.0 ? std::sqrt(k) : 0.5 * (0.5 * c + std::sqrt(discriminant));
}

}  // namespace wb
