#pragma once
/// @file
/// Where a plant's energy went, integrated over a run: the plants carry it as states when asked
/// (PlantOptions::track_energy), so that W_pm = ΔE_kin + ΔE_pot + losses can be checked.

namespace wb {

/// Work and losses so far [J].
struct EnergyLedger {
  double prime_mover_j = 0.0;      ///< work of the engine or motor at its shaft (net: less when regenerating)
  double regenerated_j = 0.0;      ///< of that, what flowed back into it: a motor's regeneration, an engine motored (≥ 0)
  double accessories_j = 0.0;      ///< taken by the accessories
  double clutch_slip_j = 0.0;      ///< dissipated in the slipping clutch
  double gears_j = 0.0;            ///< lost in gearbox and final drive (their efficiencies)
  double shaft_damping_j = 0.0;    ///< dissipated in the shafts' damping
  double tyre_slip_j = 0.0;        ///< dissipated in the tyres' longitudinal slip
  double rolling_j = 0.0;          ///< rolling resistance of vehicle and trailer
  double aero_j = 0.0;             ///< aerodynamic drag
  double friction_brakes_j = 0.0;  ///< friction brakes of vehicle and trailer
  double retarder_j = 0.0;         ///< retarder
  double coupling_damping_j = 0.0; ///< dissipated in the trailer coupling
  double potential_j = 0.0;        ///< gain of potential energy, ∫ m·g·sin θ·v dt
  double discrete_j = 0.0;         ///< kinetic energy the parts' joining and parting changed at once (clutch lock, shift)
  /// Every loss, accessories included.
  double losses_j() const {
    return accessories_j + clutch_slip_j + gears_j + shaft_damping_j + tyre_slip_j + rolling_j + aero_j +
           friction_brakes_j + retarder_j + coupling_damping_j;
  }
};

}  // namespace wb
