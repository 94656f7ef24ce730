#include "estimators/multi_forgetting_rls.hpp"

#include <cmath>
#include <string>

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
    WB_CHECK(std::isfinite(lambda(i)) && lambda(i) > 0.0 && lambda(i) <= 1.0,
             setting("lambda", i, lambda(i)) + " is outside (0, 1]");
    WB_CHECK(!std::isnan(p_min(i)) && p_min(i) >= 0.0 && std::isfinite(p_min(i)),
             setting("p_min", i, p_min(i)) + " must be finite and >= 0");
    WB_CHECK(!std::isnan(p_max(i)) && p_max(i) >= p_min(i) && p_max(i) > 0.0,
             setting("p_max", i, p_max(i)) + " must be > 0 and >= p_min");
    WB_CHECK(std::isfinite(p0(i)) && p0(i) > 0.0, setting("p0", i, p0(i)) + " must be finite and > 0");
    WB_CHECK(p0(i) >= p_min(i) && p0(i) <= p_max(i), setting("p0", i, p0(i)) + " is outside [p_min, p_max]");
    WB_CHECK(!std::isnan(theta_min(i)) && !std::isnan(theta_max(i)) && theta_min(i) <= theta_max(i),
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
  p_ = options_.p0;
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
  for (int i = 0; i < N; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const double denom = options_.lambda(i) + phi(i) * phi(i) * p_(i);
    const double gain = p_(i) * phi(i) / denom;
    theta_(i) += gain * result.error;
    double p_new = p_(i) / denom;
    if (!std::isfinite(p_new) || p_new <= 0.0) {
      ++p_losses_[ui];
      p_new = options_.p_max(i) < std::numeric_limits<double>::infinity() ? options_.p_max(i) : options_.p0(i);
      result.p_clamped |= 1u << ui;
    }
    if (p_new > options_.p_max(i)) {
      p_new = options_.p_max(i);
      ++p_clamps_[ui];
      result.p_clamped |= 1u << ui;
    } else if (p_new < options_.p_min(i)) {
      p_new = options_.p_min(i);
      ++p_clamps_[ui];
      result.p_clamped |= 1u << ui;
    }
    p_(i) = p_new;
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
