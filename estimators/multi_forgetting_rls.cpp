#include "estimators/multi_forgetting_rls.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/Cholesky>

#include "core/error.hpp"

namespace wb {
namespace {

std::string setting(const char* name, int i, double value) {
  return std::string("multiple-forgetting RLS: ") + name + "[" + std::to_string(i) + "] = " + std::to_string(value);
}

}  // namespace

template <int N>
void MultiForgettingRls<N>::Options::validate() const {
  for (int i = 0; i < N; ++i) {
    require_input(std::isfinite(lambda(i)) && lambda(i) > 0.0 && lambda(i) <= 1.0,
             setting("lambda", i, lambda(i)) + " is outside (0, 1]");
    require_input(!std::isnan(p_min(i)) && p_min(i) >= 0.0 && std::isfinite(p_min(i)),
             setting("p_min", i, p_min(i)) + " must be finite and >= 0");
    require_input(!std::isnan(p_max(i)) && p_max(i) >= p_min(i) && p_max(i) > 0.0,
             setting("p_max", i, p_max(i)) + " must be > 0 and >= p_min");
    require_input(std::isfinite(p0(i)) && p0(i) > 0.0, setting("p0", i, p0(i)) + " must be finite and > 0");
    require_input(p0(i) >= p_min(i) && p0(i) <= p_max(i), setting("p0", i, p0(i)) + " is outside [p_min, p_max]");
    require_input(!std::isnan(theta_min(i)) && !std::isnan(theta_max(i)) && theta_min(i) <= theta_max(i),
             setting("theta_min", i, theta_min(i)) + " must be <= theta_max");
  }
}

template <int N>
MultiForgettingRls<N>::MultiForgettingRls(const Options& options, const Vector& theta0) : options_(options) {
  options_.validate();
  reset(theta0);
}

template <int N>
void MultiForgettingRls<N>::reset(const Vector& theta0) {
  for (int i = 0; i < N; ++i) WB_CHECK(std::isfinite(theta0(i)), setting("theta0", i, theta0(i)) + " is not finite");
  theta_ = theta0.cwiseMax(options_.theta_min).cwiseMin(options_.theta_max);
  p_ = options_.p0.asDiagonal();
}

template <int N>
void MultiForgettingRls<N>::repair_p() {
  ++p_losses_;
  Vector d = p_.diagonal();
  for (int i = 0; i < N; ++i) {
    if (!std::isfinite(d(i)) || d(i) <= 0.0) d(i) = options_.p0(i);
  }
  p_ = d.asDiagonal();
}

template <int N>
typename MultiForgettingRls<N>::UpdateResult MultiForgettingRls<N>::update(const Vector& phi, double y) {
  UpdateResult result;
  result.error = y - phi.dot(theta_);
  if (!std::isfinite(result.error) || !phi.allFinite()) {
    ++rejected_;  // a NaN or infinite input would corrupt θ̂ and P for good: skip it, say so
    return result;
  }
  ++updates_;
  p_.diagonal().array() /= options_.lambda.array();  // forgetting: random-walk time update
  const Vector p_phi = p_ * phi;
  const Vector gain = p_phi / (1.0 + phi.dot(p_phi));
  const bool gain_ok = gain.allFinite();  // false only on overflow (P or φ near the double range)
  if (gain_ok) {
    theta_ += gain * result.error;
    p_ -= gain * p_phi.transpose();
    p_ = 0.5 * (p_ + p_.transpose()).eval();
  }
  const Eigen::LDLT<Matrix> ldlt(p_);
  if (!gain_ok || !p_.allFinite() || ldlt.info() != Eigen::Success || !(ldlt.vectorD().array() > 0.0).all()) {
    repair_p();  // θ̂ is left as it was when the gain was not finite
    result.p_lost = true;
    result.p_clamped = (1u << N) - 1u;
  }
  for (int i = 0; i < N; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const double pii = p_(i, i);
    const double bound = std::clamp(pii, options_.p_min(i), options_.p_max(i));
    if (bound != pii) {
      const double scale = std::sqrt(bound / pii);  // congruence: P stays positive definite
      p_.row(i) *= scale;
      p_.col(i) *= scale;
      p_(i, i) = bound;
      ++p_clamps_[ui];
      result.p_clamped |= 1u << ui;
    }
    if (theta_(i) > options_.theta_max(i)) {
      theta_(i) = options_.theta_max(i);
      ++projections_[ui];
      result.projected |= 1u << ui;
    } else if (theta_(i) < options_.theta_min(i)) {
      theta_(i) = options_.theta_min(i);
      ++projections_[ui];
      result.projected |= 1u << ui;
    }
  }
  return result;
}

template class MultiForgettingRls<1>;
template class MultiForgettingRls<2>;
template class MultiForgettingRls<3>;

}  // namespace wb
