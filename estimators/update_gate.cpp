#include "estimators/update_gate.hpp"

#include <cmath>
#include <string>

#include "core/error.hpp"

namespace wb {

void UpdateGate::Options::validate() const {
  require_input(std::isfinite(hold_s) && hold_s >= 0.0, "update gate: hold_s = " + std::to_string(hold_s) + " must be >= 0");
  require_input(std::isfinite(settle_s) && settle_s >= 0.0,
           "update gate: settle_s = " + std::to_string(settle_s) + " must be >= 0");
}

UpdateGate::UpdateGate(const Options& options) : options_(options) { options_.validate(); }

void UpdateGate::notify_event(double t_s) {
  if (t_s > last_event_s_) last_event_s_ = t_s;
}

bool UpdateGate::evaluate(double t_s, bool conditions_hold) {
  if (!conditions_hold || t_s - last_event_s_ < options_.hold_s) {
    open_since_s_ = kNever;
    return false;
  }
  if (open_since_s_ == kNever) open_since_s_ = t_s;
  return t_s - open_since_s_ >= options_.settle_s;
}

}  // namespace wb
