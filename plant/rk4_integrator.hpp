#pragma once
/// @file
/// Classic explicit Runge–Kutta (RK4) at a fixed step, with event location: the integrator of the
/// longitudinal plant.
///
/// Why not SUNDIALS here: the plant is a small non-stiff ODE whose inputs (pedal, brake) jump at
/// every 10 ms tick. A multistep method (CVODE) either carries its history across those jumps
/// (an error about 100× its tolerance after each step of the pedal) or restarts at every tick
/// (about 2 µs a restart); ARKODE's fixed-step ERK spends about 0.9 µs of bookkeeping per 10 ms step
/// on a two-state system, against about 80 ns for the four right-hand sides themselves
/// (bench/integrator_bench.cpp measures all three in one run). A one-step method started afresh at
/// every tick treats each input jump exactly, and fixed steps cost only the right-hand sides.
///
/// One step from (t, y) of length h:
///   k1 = f(t, y), k2 = f(t + h/2, y + h/2·k1), k3 = f(t + h/2, y + h/2·k2), k4 = f(t + h, y + h·k3)
///   y(t + h) = y + h/6·(k1 + 2·k2 + 2·k3 + k4)                       (local error O(h⁵))
/// Events: root function g_i fires when it falls from > 0 to ≤ 0 over a step. Its time τ within the
/// step is located by the Illinois variant of regula falsi on g_i(RK4 step of length τ) to within
/// kEventTimeTolerance, and the integrator stops just past it (g_i ≤ 0), as CVODE's root finding does.

#include <array>
#include <cstddef>
#include <cstdint>

namespace wb {

/// Most states a plant integrates.
inline constexpr std::size_t kMaxStates = 64;
/// Most root functions a plant watches.
inline constexpr std::size_t kMaxRoots = 8;
/// Events are located to within this time [s].
inline constexpr double kEventTimeTolerance = 1e-10;

/// An ODE ẏ = f(t, y) with root functions, as the integrator sees it.
class OdeSystem {
 public:
  virtual ~OdeSystem() = default;
  /// Number of states n ≤ kMaxStates.
  virtual std::size_t state_count() const = 0;
  /// ẏ = f(t, y) for the system's current discrete state and inputs.
  virtual void calc_derivatives(double t, const double* y, double* ydot) const = 0;
  /// Number of root functions ≤ kMaxRoots.
  virtual std::size_t root_count() const = 0;
  /// g(t, y); an event is g_i falling to ≤ 0 (a root that cannot fire returns +1).
  virtual void calc_roots(double t, const double* y, double* g) const = 0;
};

/// What advance() did.
struct AdvanceOutcome {
  std::uint32_t events = 0;  ///< bit i set: root i fired at the time reached (0: t_stop was reached)
};

/// RK4 at a fixed step with event location (see the file comment).
class Rk4Integrator {
 public:
  /// Integrates `system`, which must outlive the integrator.
  explicit Rk4Integrator(const OdeSystem& system);

  /// One RK4 step of length h from (t, y) into y_out (may alias nothing; no event check).
  void step(double t, const double* y, double h, double* y_out) const;
  /// Advances (t, y) towards t_stop in steps of at most h_max, each step ending no later than
  /// t_stop; stops early at the first event, located as the file comment says.
  AdvanceOutcome advance(double& t, double* y, double t_stop, double h_max);
  /// Steps taken so far (event location's trial steps not counted).
  long steps() const { return steps_; }
  /// Right-hand-side evaluations so far, event location included.
  long rhs_evaluations() const { return rhs_evaluations_; }

 private:
  double locate(double t, const double* y, double h, std::size_t root, double g0, double g1) const;
  double root_after(double t, const double* y, double tau, std::size_t root) const;

  const OdeSystem& system_;
  long steps_ = 0;
  mutable long rhs_evaluations_ = 0;
};

/// The rate of a mode λ² + c·λ + k = 0 (a spring k and damper c per unit of the two bodies'
/// inverse inertias) that sets a step through |λ·h| ≤ phase: |λ| = √k for an oscillating pair;
/// half the faster real root of an overdamped one, because RK4 follows a decaying real mode to 2 %
/// per step at |λ·h| = 1 (R(−1) = 0.375 against e⁻¹ = 0.368) where an oscillation needs 0.5.
double mode_step_rate(double k, double c);

}  // namespace wb
