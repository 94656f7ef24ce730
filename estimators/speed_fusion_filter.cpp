#include "estimators/speed_fusion_filter.hpp"

#include <cmath>
#include <string>

#include "core/error.hpp"

namespace wb {
namespace {

void check(bool ok, const char* name, int i, double value, const char* range) {
  require_input(ok, std::string("speed fusion filter: ") + name + "[" + std::to_string(i) + "] = " +
                        std::to_string(value) + " is outside " + range);
}

}  // namespace

void SpeedFusionFilter::Options::validate() const {
  for (int i = 0; i < kSize; ++i) {
    check(std::isfinite(q(i)) && q(i) >= 0.0, "q", i, q(i), "[0, inf)");
    check(std::isfinite(r(i)) && r(i) > 0.0, "r", i, r(i), "(0, inf)");
    check(std::isfinite(p0(i)) && p0(i) > 0.0, "p0", i, p0(i), "(0, inf)");
  }
  require_input(std::isfinite(q_accel_random_walk) && q_accel_random_walk >= 0.0,
                "speed fusion filter: q_accel_random_walk = " + std::to_string(q_accel_random_walk) +
                    " is outside [0, inf)");
}

SpeedFusionFilter::SpeedFusionFilter(const Options& options) : options_(options) { options_.validate(); }

void SpeedFusionFilter::reset(double speed_mps, double accel_mps2) {
  WB_CHECK(std::isfinite(speed_mps) && std::isfinite(accel_mps2), "speed fusion filter: reset to a non-finite state");
  filter_.reset(Vector(0.0, speed_mps, accel_mps2), Matrix(options_.p0.asDiagonal()));
  initialised_ = true;
}

void SpeedFusionFilter::predict(double dt_s, double accel_input_mps2) {
  if (!std::isfinite(accel_input_mps2)) {
    predict(dt_s);
    return;
  }
  predict_with(dt_s, 0.0, accel_input_mps2, options_.q(kAccel));
}

void SpeedFusionFilter::predict(double dt_s) { predict_with(dt_s, 1.0, 0.0, options_.q_accel_random_walk); }

void SpeedFusionFilter::predict_with(double dt_s, double f33, double u, double q_accel) {
  WB_CHECK(std::isfinite(dt_s) && dt_s > 0.0, "speed fusion filter: prediction step must be > 0");
  if (!initialised_) return;
  Matrix f;
  f << 1.0, dt_s, 0.5 * dt_s * dt_s,  //
      0.0, 1.0, dt_s,                 //
      0.0, 0.0, f33;
  Vector x = f * filter_.x();
  x(kAccel) += u;  // B·u, B = [0, 0, 1]ᵀ
  filter_.predict(x, f, Vector(options_.q(kPosition), options_.q(kSpeed), q_accel).asDiagonal());
}

bool SpeedFusionFilter::update(int index, double z, double r) {
  WB_CHECK(index >= 0 && index < kSize, "speed fusion filter: state index out of range");
  WB_CHECK(std::isfinite(r) && r > 0.0, "speed fusion filter: measurement variance must be > 0");
  if (!initialised_ || !std::isfinite(z)) return false;
  const Eigen::Matrix<double, 1, kSize> h = Matrix::Identity().row(index);  // z = e_iᵀ·x + noise
  return filter_.update<1>(Eigen::Matrix<double, 1, 1>(z), h, Eigen::Matrix<double, 1, 1>(r)).applied;
}

}  // namespace wb
