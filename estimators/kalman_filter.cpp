#include "estimators/kalman_filter.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>

#include "core/error.hpp"

namespace wb::kalman_detail {

bool all_finite(const Eigen::Ref<const Eigen::MatrixXd>& m) { return m.allFinite(); }

bool repair_covariance(Eigen::Ref<Eigen::MatrixXd> p, double floor_fraction) {
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(p);
  if (ldlt.info() == Eigen::Success && (ldlt.vectorD().array() > 0.0).all()) return false;
  // Floor the eigenvalues: the nearest positive definite matrix in the Frobenius sense, up to the floor.
  const double scale = std::max(p.diagonal().cwiseAbs().maxCoeff(), 1e-300);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(p);
  Eigen::VectorXd d = eig.eigenvalues().cwiseMax(floor_fraction * scale);
  p = eig.eigenvectors() * d.asDiagonal() * eig.eigenvectors().transpose();
  p = (0.5 * (p + p.transpose())).eval();
  return true;
}

void throw_bad_initial_covariance() {
  throw InternalError("KalmanFilter: the initial state must be finite and its covariance symmetric positive definite");
}

}  // namespace wb::kalman_detail
