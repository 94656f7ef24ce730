#pragma once
/// @file
/// The decoded bus as an estimator sees it: the latest value of every signal it may read, with the
/// time of the frame that carried it. SI units (fractions for percentages); a signal the bus reported
/// as "not available" or "error" holds NaN.

#include <array>
#include <cmath>
#include <cstdint>
#include <string_view>

namespace wb {

/// Every signal a decoder can deliver. Units are SI; J1939 percentages arrive as fractions.
enum class SignalId : std::uint8_t {
  kWheelSpeed,             ///< wheel-based vehicle speed [m/s] (J1939 SPN 84)
  kEngineSpeed,            ///< engine speed [rad/s] (SPN 190)
  kActualEngineTorque,     ///< actual engine torque, indicated, fraction of reference torque (SPN 513)
  kNominalFrictionTorque,  ///< nominal friction torque, fraction of reference torque (SPN 514)
  kAcceleratorPedal,       ///< accelerator pedal position [0, 1] (SPN 91)
  kBrakeSwitch,            ///< service brake switch, 1 = depressed (SPN 597)
  kClutchSwitch,           ///< clutch switch, 1 = depressed (SPN 598)
  kCurrentGear,            ///< transmission current gear, 0 = neutral, < 0 reverse (SPN 523)
  kMotorTorque,            ///< traction motor torque as the inverter reports it [N·m]
  kVehicleSpeed,           ///< vehicle speed computed from the motor speed [m/s]
  kLongitudinalAccel,      ///< longitudinal acceleration from the brake ECU: specific force [m/s²]
  kCount                   ///< number of signals, not a signal
};

/// Number of signals in SignalId.
inline constexpr std::size_t kSignalCount = static_cast<std::size_t>(SignalId::kCount);

/// Short snake_case name of a signal, as used in files and messages.
std::string_view signal_name(SignalId id);

/// One decoded signal: its value, when the carrying frame was received, and how many frames have
/// carried it so far (so an estimator can tell new data from held data).
struct SignalValue {
  double value = std::nan("");  ///< SI value, NaN when not available or in error
  double t_s = -1.0;            ///< receive time of the last frame carrying it [s]; < 0 never received
  std::uint64_t count = 0;      ///< frames received carrying this signal
};

/// The latest value of every signal.
class SignalSnapshot {
 public:
  /// The latest value of `id`.
  const SignalValue& get(SignalId id) const { return values_[static_cast<std::size_t>(id)]; }
  /// The value of `id` (NaN if never received or not available).
  double value(SignalId id) const { return get(id).value; }
  /// Stores a newly decoded value of `id` received at t_s.
  void set(SignalId id, double value, double t_s) {
    SignalValue& v = values_[static_cast<std::size_t>(id)];
    v.value = value;
    v.t_s = t_s;
    ++v.count;
  }

 private:
  std::array<SignalValue, kSignalCount> values_{};
};

}  // namespace wb
