#pragma once
/// @file
/// Recursive least squares with one forgetting factor per parameter, in the decoupled form of
/// Vahidi, Stefanopoulou & Peng (2005), Veh. Syst. Dyn. 43(1):31–55 (seed 001 §3.5).
///
/// Model   y_k = φ_kᵀ·θ + e_k, θ ∈ ℝᴺ.  Each parameter i has its own scalar "covariance" P_i and
/// forgetting factor λ_i; all are corrected from the same a-priori prediction error:
///   e_k   = y_k − φ_kᵀ·θ̂_{k−1}
///   k_i   = P_i·φ_i / (λ_i + φ_i²·P_i)
///   θ̂_i  += k_i·e_k
///   P_i   = (1 − k_i·φ_i)·P_i/λ_i  = P_i/(λ_i + φ_i²·P_i)      (same value, always > 0 for P_i > 0)
/// then P_i is clamped to [p_min_i, p_max_i] and θ̂_i projected onto [theta_min_i, theta_max_i].
///
/// Why the P clamp: with forgetting, P_i grows as λ_i^−n whenever φ_i ≈ 0 (no excitation: cruise,
/// coasting). The first sample after such a stretch then gets a huge gain and any model error is
/// amplified ("covariance wind-up", seed 001 §3.4 H2). p_max bounds that gain; p_min keeps the
/// estimator alert (a lower bound on the gain) after long strongly-excited stretches. Every clamp
/// is counted and reported, not hidden (STYLE.md §8). A P_i that is not finite or not positive
/// (impossible in exact arithmetic with the form above) is also counted, then clamped.
///
/// P here is the normalised covariance: Cov(θ̂ − θ) ≈ σ_e²·P for white equation error of variance
/// σ_e². Its unit is [θ_i]²/[y]².
///
/// The class knows nothing about vehicles: the regressor and the meaning of the parameters belong
/// to a measurement model (STYLE.md §8). Instantiated for N = 1, 2, 3.

#include <array>
#include <cstdint>
#include <limits>

#include <Eigen/Core>

namespace wb {

/// Decoupled multiple-forgetting-factor RLS (see file comment) for N parameters.
template <int N>
class MultiForgettingRls {
 public:
  /// A vector of N parameters, regressors or per-parameter settings.
  using Vector = Eigen::Matrix<double, N, 1>;

  /// Per-parameter settings. Defaults: no forgetting, P0 = 1, no clamps, no projection.
  struct Options {
    Vector lambda = Vector::Constant(1.0);  ///< forgetting factor per update, in (0, 1] [-]
    Vector p0 = Vector::Constant(1.0);      ///< initial P, > 0, within [p_min, p_max] [θ²/y²]
    Vector p_min = Vector::Constant(0.0);   ///< lower clamp of P, ≥ 0 [θ²/y²]
    Vector p_max = Vector::Constant(std::numeric_limits<double>::infinity());  ///< upper clamp of P
    Vector theta_min = Vector::Constant(-std::numeric_limits<double>::infinity());  ///< projection, lower
    Vector theta_max = Vector::Constant(std::numeric_limits<double>::infinity());   ///< projection, upper
    /// Throws InternalError naming the first setting that is NaN or out of its domain.
    void validate() const;
  };

  /// What one update did.
  struct UpdateResult {
    double error = 0.0;             ///< a-priori prediction error e_k [y]
    std::uint32_t p_clamped = 0;    ///< bit i set: P_i was clamped (or repaired) this update
    std::uint32_t projected = 0;    ///< bit i set: θ̂_i was projected onto its bounds this update
  };

  /// Starts from θ̂ = theta0 (projected onto the bounds) and P = options.p0. Validates the options.
  MultiForgettingRls(const Options& options, const Vector& theta0);

  /// One RLS step with regressor `phi` and measurement `y`. Allocation-free. A non-finite φ or y is
  /// rejected (θ̂ and P unchanged, UpdateResult::error NaN, rejected_count() incremented).
  UpdateResult update(const Vector& phi, double y);
  /// The prediction φᵀ·θ̂ for a regressor.
  double predict(const Vector& phi) const { return phi.dot(theta_); }
  /// Restarts from θ̂ = theta0 and P = p0 (the counters are kept).
  void reset(const Vector& theta0);

  /// Current parameter estimate θ̂.
  const Vector& theta() const { return theta_; }
  /// Current P_i (the diagonal of the decoupled covariance).
  const Vector& p() const { return p_; }
  /// The options it was built with.
  const Options& options() const { return options_; }
  /// Number of updates so far.
  std::uint64_t update_count() const { return updates_; }
  /// Number of updates rejected for a non-finite regressor or measurement.
  std::uint64_t rejected_count() const { return rejected_; }
  /// How many updates clamped P_i to [p_min_i, p_max_i].
  std::uint64_t p_clamp_count(int i) const { return p_clamps_[static_cast<std::size_t>(i)]; }
  /// How many times P_i was found not finite or ≤ 0 (loss of positive definiteness) and repaired.
  std::uint64_t p_loss_count(int i) const { return p_losses_[static_cast<std::size_t>(i)]; }
  /// How many updates projected θ̂_i onto its bounds.
  std::uint64_t projection_count(int i) const { return projections_[static_cast<std::size_t>(i)]; }

 private:
  Options options_;
  Vector theta_;
  Vector p_;
  std::uint64_t updates_ = 0;
  std::uint64_t rejected_ = 0;
  std::array<std::uint64_t, N> p_clamps_{};
  std::array<std::uint64_t, N> p_losses_{};
  std::array<std::uint64_t, N> projections_{};
};

extern template class MultiForgettingRls<1>;
extern template class MultiForgettingRls<2>;
extern template class MultiForgettingRls<3>;

}  // namespace wb
