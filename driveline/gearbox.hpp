#pragma once
/// @file
/// Stepped gearbox with per-gear ratio and efficiency and a shift that interrupts torque.
///
/// @system Gearbox
/// inputs:  requested gear g* (0 = neutral), time t [s]
/// output:  engaged gear g (0 while a shift is under way), ratio i_g, efficiency η_g
/// state:   engaged gear, target gear, time the shift ends
/// A change of gear disengages at once and engages the target shift_time_s later: torque is
/// interrupted for that long (manual and automated boxes without powershift). A single reduction
/// is a gearbox of one ratio that is never shifted.

#include <vector>

namespace wb {

/// Who shifts a gearbox, and whether it shifts at all.
enum class GearboxKind {
  kManual,           ///< the driver shifts, with the clutch pedal
  kAutomated,        ///< an automated manual transmission: its controller shifts by a schedule, no pedal
  kSingleReduction,  ///< one ratio, never shifted (an electric drive)
};

/// Parameters of a stepped gearbox.
struct GearboxParams {
  GearboxKind kind = GearboxKind::kManual;  ///< who shifts it
  std::vector<double> ratios;        ///< i_g per forward gear, first gear first [-], > 0, decreasing
  std::vector<double> efficiencies;  ///< η_g per forward gear [-], (0, 1]
  double inertia_kgm2 = 0.0;         ///< rotating parts referred to the input shaft [kg·m²]
  double shift_time_s = 0.0;         ///< torque interruption of one shift [s]

  /// A direct drive: one ratio of 1, lossless, no inertia (a vehicle without a gearbox).
  static GearboxParams direct_drive();

  /// Throws InputError naming the first parameter that is NaN or outside its domain.
  void validate() const;
};

/// The gearbox's discrete state machine.
class Gearbox {
 public:
  /// Validates the parameters; starts in neutral.
  explicit Gearbox(GearboxParams params);

  /// Asks for gear g at time t. A different gear starts a shift unless one is under way; neutral
  /// disengages at once.
  void request(int gear, double t_s);
  /// Completes a shift whose end time has come (t ≥ shift end).
  void update(double t_s);
  /// Gear transmitting torque now, 0 for neutral or during a shift.
  int engaged() const { return engaged_; }
  /// Gear being shifted into (equals engaged() when not shifting).
  int target() const { return target_; }
  /// True while a shift interrupts torque.
  bool shifting() const { return target_ != engaged_; }
  /// Time the running shift ends [s] (meaningless when not shifting).
  double shift_end_s() const { return shift_end_s_; }
  /// Number of forward gears.
  int gear_count() const { return static_cast<int>(params_.ratios.size()); }
  /// i_g of forward gear g (1-based; inline: the plant's right-hand side reads it four times a step).
  double ratio(int gear) const {
    check_gear(gear);
    return params_.ratios[static_cast<std::size_t>(gear - 1)];
  }
  /// η_g of forward gear g (1-based).
  double efficiency(int gear) const {
    check_gear(gear);
    return params_.efficiencies[static_cast<std::size_t>(gear - 1)];
  }
  /// The parameters.
  const GearboxParams& params() const { return params_; }

 private:
  void check_gear(int gear) const;  // throws InternalError for a gear that does not exist
  GearboxParams params_;
  int engaged_ = 0;
  int target_ = 0;
  double shift_end_s_ = 0.0;
};

}  // namespace wb
