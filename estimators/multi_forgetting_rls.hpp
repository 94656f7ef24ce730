#pragma once
/// @file
/// Recursive least squares with one forgetting factor per parameter and a full covariance
/// (joint form; the multiple-forgetting idea of Vahidi, Stefanopoulou & Peng 2005, Veh. Syst. Dyn.
/// 43(1):31–55, [Shuttle 2024] §3.5, without their decoupling of the covariance).
///
/// Model   y_k = φ_kᵀ·θ + e_k, θ ∈ ℝᴺ, P ∈ ℝᴺˣᴺ symmetric positive definite. Per update:
///   forgetting   P_ii ← P_ii/λ_i   (diagonal only: P ← P + diag((1/λ_i − 1)·P_ii))
///   e_k   = y_k − φ_kᵀ·θ̂_{k−1}
///   K     = P·φ/(1 + φᵀ·P·φ)
///   θ̂   += K·e_k
///   P     = P − K·φᵀ·P, symmetrised
/// then P is checked (LDLT), its diagonal clamped to [p_min, p_max] and θ̂_i projected onto
/// [theta_min_i, theta_max_i]. For N = 1 this is exactly the textbook exponential-forgetting RLS
/// (P ← P/(λ + φ²·P)); for λ_i all 1 it is ordinary RLS.
///
/// Why the forgetting touches the diagonal only: it is the Kalman time update of a random-walk
/// parameter model, Q = diag((1/λ_i − 1)·P_ii): each parameter's variance grows by 1/λ_i per update,
/// and the correlations shrink, so an old measurement of a combination of parameters stops
/// constraining any of them once one of them has been forgotten. Two alternatives were measured on
/// rls_mff (estimators/rls_mff.hpp) and rejected:
///  - the decoupled form (one scalar P_i per parameter, Vahidi 2005): P_i shrinks with all of φ_i²,
///    including the part another, fast parameter explains, so the slow parameter converges like n^−r;
///  - vector-type forgetting P ← Λ^−½·P·Λ^−½: a congruence keeps the correlations, so an old
///    measurement of a combination turns, as the fast parameter is forgotten, into a measurement of
///    the slow parameter alone; replaying the demo study's samples, the mass still ended up to
///    +15 % off (P0 = 1e-8) or +6 % (1e-6), worse with steeper grades.
///
/// Why the P clamp: with forgetting, P_ii grows as λ_i^−n whenever parameter i is not excited
/// (φ_i ≈ 0, or φ_i in a fixed ratio to a faster parameter's regressor). The first sample after such
/// a stretch then gets a huge gain and any model error is amplified ("covariance wind-up", [Shuttle 2024]
/// §3.4 H2). p_max bounds that gain; p_min keeps the estimator alert (a lower bound on the gain)
/// after long strongly-excited stretches. A clamp scales row and column i by √(bound/P_ii), which
/// keeps P positive definite and the correlations unchanged. Every clamp is counted and reported,
/// not hidden. A P that is not finite or not positive definite (impossible in exact
/// arithmetic; the update above keeps P symmetric positive definite) is counted as a loss and
/// replaced by its diagonal (non-positive or non-finite entries by p0), then clamped; when the gain
/// itself is not finite (overflow) θ̂ is not updated either.
///
/// P here is the normalised covariance: Cov(θ̂ − θ) ≈ σ_e²·P for white equation error of variance
/// σ_e². Its unit is [θ_i]·[θ_j]/[y]².
///
/// The class knows nothing about vehicles: the regressor and the meaning of the parameters belong
/// to a measurement model. Instantiated for N = 1, 2, 3.

#include <array>
#include <cstdint>
#include <limits>

#include <Eigen/Core>

namespace wb {

/// Joint RLS with one forgetting factor per parameter (see file comment) for N parameters.
template <int N>
class MultiForgettingRls {
 public:
  /// A vector of N parameters, regressors or per-parameter settings.
  using Vector = Eigen::Matrix<double, N, 1>;
  /// An N×N matrix (the covariance P).
  using Matrix = Eigen::Matrix<double, N, N>;

  /// Per-parameter settings. Defaults: no forgetting, P0 = I, no clamps, no projection.
  struct Options {
    Vector lambda = Vector::Constant(1.0);  ///< forgetting factor per update, in (0, 1] [-]
    Vector p0 = Vector::Constant(1.0);      ///< initial P diagonal (P0 = diag(p0)), within [p_min, p_max] [θ²/y²]
    Vector p_min = Vector::Constant(0.0);   ///< lower clamp of the P diagonal, ≥ 0 [θ²/y²]
    Vector p_max = Vector::Constant(std::numeric_limits<double>::infinity());  ///< upper clamp of the P diagonal
    Vector theta_min = Vector::Constant(-std::numeric_limits<double>::infinity());  ///< projection, lower
    Vector theta_max = Vector::Constant(std::numeric_limits<double>::infinity());   ///< projection, upper
    /// Throws InputError naming the first setting that is NaN or out of its domain.
    void validate() const;
  };

  /// What one update did.
  struct UpdateResult {
    double error = 0.0;             ///< a-priori prediction error e_k [y]
    std::uint32_t p_clamped = 0;    ///< bit i set: P_ii was clamped (or repaired) this update
    std::uint32_t projected = 0;    ///< bit i set: θ̂_i was projected onto its bounds this update
    bool p_lost = false;            ///< P was found not positive definite this update and repaired
  };

  /// Starts from θ̂ = theta0 (projected onto the bounds) and P = diag(options.p0). Validates the options.
  MultiForgettingRls(const Options& options, const Vector& theta0);

  /// One RLS step with regressor `phi` and measurement `y`. Allocation-free. A non-finite φ or y is
  /// rejected (θ̂ and P unchanged, UpdateResult::error NaN, rejected_count() incremented).
  UpdateResult update(const Vector& phi, double y);
  /// The prediction φᵀ·θ̂ for a regressor.
  double predict(const Vector& phi) const { return phi.dot(theta_); }
  /// Restarts from θ̂ = theta0 and P = diag(p0) (the counters are kept).
  void reset(const Vector& theta0);

  /// Current parameter estimate θ̂.
  const Vector& theta() const { return theta_; }
  /// Current covariance P (symmetric positive definite).
  const Matrix& p() const { return p_; }
  /// The options it was built with.
  const Options& options() const { return options_; }
  /// Number of updates so far.
  std::uint64_t update_count() const { return updates_; }
  /// Number of updates rejected for a non-finite regressor or measurement.
  std::uint64_t rejected_count() const { return rejected_; }
  /// How many updates clamped P_ii to [p_min_i, p_max_i].
  std::uint64_t p_clamp_count(int i) const { return p_clamps_[static_cast<std::size_t>(i)]; }
  /// How many times P was found not finite or not positive definite and repaired.
  std::uint64_t p_loss_count() const { return p_losses_; }
  /// How many updates projected θ̂_i onto its bounds.
  std::uint64_t projection_count(int i) const { return projections_[static_cast<std::size_t>(i)]; }

 private:
  void repair_p();

  Options options_;
  Vector theta_;
  Matrix p_;
  std::uint64_t updates_ = 0;
  std::uint64_t rejected_ = 0;
  std::uint64_t p_losses_ = 0;
  std::array<std::uint64_t, N> p_clamps_{};
  std::array<std::uint64_t, N> projections_{};
};

extern template class MultiForgettingRls<1>;
extern template class MultiForgettingRls<2>;
extern template class MultiForgettingRls<3>;

}  // namespace wb
