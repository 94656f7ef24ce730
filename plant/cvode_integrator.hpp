#pragma once
/// @file
/// A small owner of one SUNDIALS CVODE integrator (Adams–Moulton with a fixed-point nonlinear solver:
/// the longitudinal plant is not stiff) with root finding. It keeps CVODE's C API out of the plant.
///
/// CVODE keeps its step history across calls; re-initialise only where the right-hand side really
/// jumps (gear, clutch, standstill), since a re-init costs about 2 µs on the project machine.

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

namespace wb {

/// Right-hand side ẏ = f(t, y); returns 0 on success, > 0 for a recoverable failure.
using RhsFunction = int (*)(double t, const double* y, double* ydot, void* user);
/// Root functions g_i(t, y), i < root_count.
using RootFunction = int (*)(double t, const double* y, double* g, void* user);

/// The user's callbacks, handed to CVODE as its user data.
struct CvodeCallbacks {
  RhsFunction rhs = nullptr;    ///< right-hand side
  RootFunction roots = nullptr; ///< root functions (may be null when there are none)
  void* user = nullptr;         ///< passed through to both
};

/// Tolerances of the integrator.
struct CvodeTolerances {
  double relative = 1e-7;             ///< relative tolerance [-]
  std::vector<double> absolute;       ///< absolute tolerance per state, in the state's unit
};

/// Outcome of one advance.
enum class AdvanceResult { kReached, kRoot };

/// One CVODE instance for an n-state system.
class CvodeIntegrator {
 public:
  /// `directions` gives each root's crossing direction (+1 rising, −1 falling, 0 both); its size is
  /// the number of roots. `user` is passed to rhs and roots.
  /// Throws RunFailure if SUNDIALS cannot create it (nothing leaks: every part owns itself).
  CvodeIntegrator(std::size_t state_count, RhsFunction rhs, RootFunction roots, std::vector<int> directions,
                  const CvodeTolerances& tolerances, void* user);
  // CVODE holds the address of callbacks_: the object must stay where it was built.
  CvodeIntegrator(const CvodeIntegrator&) = delete;
  CvodeIntegrator& operator=(const CvodeIntegrator&) = delete;
  CvodeIntegrator(CvodeIntegrator&&) = delete;
  CvodeIntegrator& operator=(CvodeIntegrator&&) = delete;

  /// Restarts at (t, y): forgets the step history. Call after any jump of the right-hand side.
  void reinit(double t_s, const double* y);
  /// Integrates towards t_stop without passing it; stops early at a root. Throws RunFailure if
  /// CVODE fails. On return, state() and time() hold the reached point.
  AdvanceResult advance(double t_stop_s);
  /// Which roots were found by the last advance that returned kRoot (non-zero entries).
  const std::vector<int>& roots_found() const { return roots_found_; }
  /// Current state.
  const double* state() const;
  /// Current time [s].
  double time() const { return t_; }
  /// Internal steps taken since construction.
  long steps() const;
  /// Re-initialisations since construction.
  long reinits() const { return reinits_; }

 private:
  void check(int flag, const char* call) const;
  template <typename T>
  T* check_created(T* object, const char* call) const;

  // SUNDIALS objects as opaque owners (their C types stay in the .cpp). Members are destroyed in
  // reverse order of declaration: CVODE's memory first, the context the others were made in last.
  struct Deleter {
    void (*free)(void*);
    void operator()(void* p) const { free(p); }
  };
  using Owned = std::unique_ptr<void, Deleter>;
  Owned context_;  // SUNContext
  Owned y_;        // N_Vector
  Owned abstol_;   // N_Vector
  Owned solver_;   // SUNNonlinearSolver
  Owned mem_;      // CVODE memory
  CvodeCallbacks callbacks_;
  std::vector<int> roots_found_;
  double t_ = 0.0;
  long steps_before_reinit_ = 0;
  long reinits_ = 0;
  std::string last_message_;  // CVODE's last error message
};

}  // namespace wb
