#pragma once
/// @file
/// The Kalman filter the model-based estimators share: a time update with a caller-supplied
/// transition, and a measurement update with a caller-supplied innovation, Jacobian and noise, so
/// one filter serves a linear model (akf: a scalar random walk) and an extended one (ekf: the
/// caller linearises f and h about the estimate). The algorithm is kept apart from the models.
///
/// @system KalmanFilter<N>
///   state   x̂ (N), P (N×N, symmetric positive definite), in the caller's units
///   predict x̂ ← x̂⁻ (the caller's f(x̂), or F·x̂),  P ← F·P·Fᵀ + Q
///   update  S = H·P·Hᵀ + R,  K = P·Hᵀ·S⁻¹ (an LDLᵀ solve, never an inverse),
///           x̂ ← x̂ + K·ν  (ν = z − h(x̂), or z − H·x̂),
///           P ← (I − K·H)·P·(I − K·H)ᵀ + K·R·Kᵀ   (Joseph form: symmetric and positive for any K,
///           where the short form (I − K·H)·P loses both to rounding; Bucy & Joseph 1968)
///   parameters  none: F, Q, H, R are the caller's at every call
///
/// Guards: an update whose S is not positive definite, or whose inputs are not finite, is refused
/// and leaves the filter as it was (UpdateResult::applied false). After each update P is
/// symmetrised; a P that is then not positive definite (LDLᵀ with a non-positive pivot) is reported
/// (p_lost) and repaired by flooring its eigenvalues at `min_variance` of its own diagonal scale,
/// never hidden.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cmath>
#include <cstdint>

namespace wb {

/// What one measurement update did.
struct KalmanUpdateResult {
  bool applied = false;  ///< false: refused (S not positive definite, or a NaN/inf input); nothing changed
  bool p_lost = false;   ///< P came out not positive definite and was repaired
  double nis = std::nan("");  ///< normalised innovation squared νᵀ·S⁻¹·ν [-] (χ² with M degrees of freedom)
};

namespace kalman_detail {
/// Repairs a symmetric matrix that is not positive definite: eigenvalues floored at
/// floor_fraction·max(|diag|) (and at a tiny absolute floor). Returns true if it had to.
bool repair_covariance(Eigen::Ref<Eigen::MatrixXd> p, double floor_fraction);
/// True if every element is finite.
bool all_finite(const Eigen::Ref<const Eigen::MatrixXd>& m);
/// Throws the InternalError of a bad initial state or covariance.
[[noreturn]] void throw_bad_initial_covariance();
}  // namespace kalman_detail

/// Kalman filter over N states (see file comment).
template <int N>
class KalmanFilter {
 public:
  using Vector = Eigen::Matrix<double, N, 1>;
  using Matrix = Eigen::Matrix<double, N, N>;

  /// A filter at x0 with covariance p0 (symmetric positive definite; InternalError otherwise).
  KalmanFilter(const Vector& x0, const Matrix& p0) { reset(x0, p0); }

  /// Restarts at x0 with covariance p0.
  void reset(const Vector& x0, const Matrix& p0);

  /// Linear time update: x̂ ← F·x̂, P ← F·P·Fᵀ + Q.
  void predict(const Matrix& f, const Matrix& q) { predict(Vector(f * x_), f, q); }
  /// Extended time update: x̂ ← x_pred (the caller's f(x̂)), P ← F·P·Fᵀ + Q with F the Jacobian of f
  /// at x̂. A non-finite input is refused (returns false) and changes nothing.
  bool predict(const Vector& x_pred, const Matrix& f, const Matrix& q);

  /// Linear measurement update with z = H·x + v, v ~ N(0, R).
  template <int M>
  KalmanUpdateResult update(const Eigen::Matrix<double, M, 1>& z, const Eigen::Matrix<double, M, N>& h,
                            const Eigen::Matrix<double, M, M>& r) {
    return update_innovation<M>(Eigen::Matrix<double, M, 1>(z - h * x_), h, r);
  }
  /// Measurement update from the caller's innovation ν = z − h(x̂) and Jacobian H of h at x̂
  /// (extended; for a linear h, ν = z − H·x̂).
  template <int M>
  KalmanUpdateResult update_innovation(const Eigen::Matrix<double, M, 1>& innovation,
                                       const Eigen::Matrix<double, M, N>& h, const Eigen::Matrix<double, M, M>& r);

  /// The state estimate.
  const Vector& x() const { return x_; }
  /// Its covariance.
  const Matrix& p() const { return p_; }
  /// Number of updates that found P not positive definite (repaired).
  std::uint64_t p_losses() const { return p_losses_; }
  /// Number of updates refused.
  std::uint64_t refused_updates() const { return refused_; }

 private:
  static constexpr double kRepairFloor = 1e-12;  // eigenvalue floor, relative to the largest diagonal
  Vector x_ = Vector::Zero();
  Matrix p_ = Matrix::Identity();
  std::uint64_t p_losses_ = 0;
  std::uint64_t refused_ = 0;
};

template <int N>
void KalmanFilter<N>::reset(const Vector& x0, const Matrix& p0) {
  if (!kalman_detail::all_finite(x0) || !kalman_detail::all_finite(p0) || !p0.isApprox(p0.transpose()) ||
      p0.ldlt().info() != Eigen::Success || !(p0.ldlt().vectorD().array() > 0.0).all()) {
    kalman_detail::throw_bad_initial_covariance();
  }
  x_ = x0;
  p_ = p0;
}

template <int N>
bool KalmanFilter<N>::predict(const Vector& x_pred, const Matrix& f, const Matrix& q) {
  if (!kalman_detail::all_finite(x_pred) || !kalman_detail::all_finite(f) || !kalman_detail::all_finite(q)) return false;
  x_ = x_pred;
  Matrix p = f * p_ * f.transpose() + q;
  p_ = 0.5 * (p + p.transpose());
  return true;
}

template <int N>
template <int M>
KalmanUpdateResult KalmanFilter<N>::update_innovation(const Eigen::Matrix<double, M, 1>& innovation,
                                                      const Eigen::Matrix<double, M, N>& h,
                                                      const Eigen::Matrix<double, M, M>& r) {
  KalmanUpdateResult result;
  if (!kalman_detail::all_finite(innovation) || !kalman_detail::all_finite(h) || !kalman_detail::all_finite(r)) {
    ++refused_;
    return result;
  }
  const Eigen::Matrix<double, N, M> pht = p_ * h.transpose();
  const Eigen::Matrix<double, M, M> s = h * pht + r;
  const Eigen::LDLT<Eigen::Matrix<double, M, M>> ldlt(s);
  if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().array() > 0.0).all()) {
    ++refused_;
    return result;
  }
  // K = P·Hᵀ·S⁻¹, as Kᵀ = S⁻¹·(H·P) (S and P symmetric)
  const Eigen::Matrix<double, N, M> k = ldlt.solve(pht.transpose()).transpose();
  result.nis = innovation.dot(ldlt.solve(innovation));
  x_ += k * innovation;
  const Matrix i_kh = Matrix::Identity() - k * h;
  Matrix p = i_kh * p_ * i_kh.transpose() + k * r * k.transpose();
  p_ = 0.5 * (p + p.transpose());
  if (kalman_detail::repair_covariance(p_, kRepairFloor)) {
    ++p_losses_;
    result.p_lost = true;
  }
  result.applied = true;
  return result;
}

}  // namespace wb
