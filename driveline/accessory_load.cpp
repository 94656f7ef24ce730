#include "driveline/accessory_load.hpp"

#include <cmath>
#include <limits>
#include <string>

#include "core/error.hpp"
#include "core/parameter_check.hpp"

namespace wb {
namespace {

bool active(const AccessoryCycle& c) { return c.torque_nm > 0.0 && c.on_s > 0.0; }

bool is_on(const AccessoryCycle& c, double t_s) {
  if (!active(c) || t_s < c.start_s) return false;
  return std::fmod(t_s - c.start_s, c.period_s) < c.on_s;
}

double next_change(const AccessoryCycle& c, double t_s) {
  if (!active(c) || c.on_s >= c.period_s) return t_s < c.start_s && active(c) ? c.start_s : std::numeric_limits<double>::infinity();
  if (t_s < c.start_s) return c.start_s;
  const double cycles = std::floor((t_s - c.start_s) / c.period_s);
  const double cycle_start = c.start_s + cycles * c.period_s;
  const double off = cycle_start + c.on_s;
  return t_s < off ? off : cycle_start + c.period_s;
}

void validate_cycle(const std::string& name, const AccessoryCycle& c) {
  check_range("accessories." + name + ".torque_nm", c.torque_nm, 0.0, 1e4);
  if (c.torque_nm == 0.0) return;
  check_range("accessories." + name + ".period_s", c.period_s, 1e-3, 1e5);
  check_range("accessories." + name + ".on_s", c.on_s, 0.0, c.period_s);
  check_range("accessories." + name + ".start_s", c.start_s, 0.0, 1e6);
}

}  // namespace

void AccessoryLoadParams::validate() const {
  check_range("accessories.torque_nm", base_torque_nm, 0.0, 1e4);
  validate_cycle("compressor", compressor);
  validate_cycle("fan", fan);
}

AccessoryLoadParams AccessoryLoadParams::scaled(double scale) const {
  AccessoryLoadParams p = *this;
  p.base_torque_nm *= scale;
  p.compressor.torque_nm *= scale;
  p.fan.torque_nm *= scale;
  return p;
}

AccessoryLoad::AccessoryLoad(AccessoryLoadParams params) : params_((params.validate(), params)) {}

double AccessoryLoad::torque_nm(double t_s) const {
  double torque = params_.base_torque_nm;
  if (is_on(params_.compressor, t_s)) torque += params_.compressor.torque_nm;
  if (is_on(params_.fan, t_s)) torque += params_.fan.torque_nm;
  return torque;
}

double AccessoryLoad::next_change_s(double t_s) const {
  return std::min(next_change(params_.compressor, t_s), next_change(params_.fan, t_s));
}

}  // namespace wb
