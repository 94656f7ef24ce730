#include "driveline/gearbox.hpp"

#include <string>

#include "core/error.hpp"
#include "core/parameter_check.hpp"

namespace wb {

GearboxParams GearboxParams::direct_drive() {
  GearboxParams p;
  p.kind = GearboxKind::kSingleReduction;
  p.ratios = {1.0};
  p.efficiencies = {1.0};
  return p;
}

void GearboxParams::validate() const {
  if (ratios.empty()) throw InputError("gearbox.ratios is empty; expected one ratio per forward gear");
  if (kind == GearboxKind::kSingleReduction && ratios.size() != 1) {
    throw InputError("gearbox.ratios has " + std::to_string(ratios.size()) + " entries; a single reduction has one");
  }
  check_values("gearbox.ratios", ratios, 0.05, 50.0);
  for (std::size_t i = 1; i < ratios.size(); ++i) {
    if (!(ratios[i] < ratios[i - 1])) {
      throw InputError("gearbox.ratios[" + std::to_string(i) + "] = " + format_number(ratios[i]) + " is not below gearbox.ratios[" +
                       std::to_string(i - 1) + "] = " + format_number(ratios[i - 1]) +
                       "; list the ratios from first gear (the largest) to top gear");
    }
  }
  check_size("gearbox.efficiencies", efficiencies.size(), ratios.size());
  check_values("gearbox.efficiencies", efficiencies, 0.5, 1.0);
  check_range("gearbox.inertia_kgm2", inertia_kgm2, 0.0, 100.0);
  check_range("gearbox.shift_time_s", shift_time_s, 0.0, 10.0);
}

Gearbox::Gearbox(GearboxParams params) : params_((params.validate(), std::move(params))) {}

void Gearbox::request(int gear, double t_s) {
  WB_CHECK(gear >= 0 && gear <= gear_count(), "requested gear " + std::to_string(gear) + " does not exist");
  if (gear == target_) return;
  if (gear == 0) {
    engaged_ = target_ = 0;
    return;
  }
  if (shifting()) return;  // one shift at a time: the new request waits for this one to end
  target_ = gear;
  engaged_ = 0;
  shift_end_s_ = t_s + params_.shift_time_s;
  update(t_s);
}

void Gearbox::update(double t_s) {
  if (shifting() && t_s >= shift_end_s_) engaged_ = target_;
}

void Gearbox::check_gear(int gear) const {
  WB_CHECK(gear >= 1 && gear <= gear_count(), "gear " + std::to_string(gear) + " does not exist");
}

}  // namespace wb
