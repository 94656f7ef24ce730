#include "core/linear_table.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace wb {

LinearTable::LinearTable(std::vector<double> x, std::vector<double> y) : x_(std::move(x)), y_(std::move(y)) {
  WB_CHECK(!x_.empty() && x_.size() == y_.size(), "a table needs matching, non-empty x and y");
  for (std::size_t i = 0; i < x_.size(); ++i) {
    WB_CHECK(std::isfinite(x_[i]) && std::isfinite(y_[i]), "table values must be finite");
    WB_CHECK(i == 0 || x_[i] > x_[i - 1], "table x must increase strictly");
  }
  if (x_.size() < 3) return;
  const double step = (x_.back() - x_.front()) / static_cast<double>(x_.size() - 1);
  for (std::size_t i = 1; i < x_.size(); ++i) {
    if (std::abs(x_[i] - x_[i - 1] - step) > 1e-9 * step) return;
  }
  uniform_step_ = step;
}

double LinearTable::operator()(double x) const {
  if (std::isnan(x)) return x;  // no segment holds NaN: answer in kind, never index past the ends
  return at(locate(x));
}

LinearTable::Position LinearTable::locate(double x) const {
  const std::size_t n = x_.size();
  if (n == 1 || x <= x_.front()) return {0, 0.0};
  if (x >= x_.back()) return {n - 1, 0.0};
  std::size_t i = 0;
  if (uniform_step_ > 0.0) {
    // The segment by arithmetic, then one step either way for the rounding of the quotient.
    i = std::min(n - 2, static_cast<std::size_t>((x - x_.front()) / uniform_step_));
    if (x < x_[i]) --i;
    else if (x >= x_[i + 1]) ++i;
  } else {
    i = static_cast<std::size_t>(std::upper_bound(x_.begin(), x_.end(), x) - x_.begin()) - 1;
  }
  return {i, (x - x_[i]) / (x_[i + 1] - x_[i])};
}


}  // namespace wb
