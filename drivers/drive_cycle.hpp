#pragma once
/// @file
/// A drive cycle as data: target speed against time, read from a CSV file `t_s,speed_kmh`
/// (the format of ../shared/data/cycles/ and scenarios/library/cycles/).

#include <ostream>
#include <string>

#include "core/linear_table.hpp"

namespace wb {

/// Target speed against time.
class DriveCycle {
 public:
  /// Reads `t_s,speed_kmh` rows (a header line first). Throws InputError with file and line for a
  /// missing file, a malformed row, a negative speed or a time that does not increase.
  static DriveCycle load_csv(const std::string& path);
  /// A cycle from breakpoints: time [s] and speed [m/s].
  DriveCycle(std::string name, LinearTable speed_mps);

  /// Target speed at t [m/s], held at the last value past the end.
  double speed_mps(double t_s) const { return speed_(t_s); }
  /// Target acceleration at t by a central difference over ±half_window_s [m/s²].
  double accel_mps2(double t_s, double half_window_s) const;
  /// Time of the last breakpoint [s].
  double duration_s() const { return speed_.x().back(); }
  /// The breakpoints: time [s] and speed [m/s].
  const LinearTable& table() const { return speed_; }
  /// Name (the file's stem).
  const std::string& name() const { return name_; }

 private:
  std::string name_;
  LinearTable speed_;
};

/// Writes a cycle as `t_s,speed_kmh` rows, the format load_csv() reads.
void write_cycle_csv(std::ostream& out, const DriveCycle& cycle);

}  // namespace wb
