#pragma once
/// @file
/// The registry side shared by the thesis's mass-only estimators (rls, rls_ff, gd; [Shuttle 2024]
/// §3.2–3.6): the parameters of their measurement model (KinematicGradeRegression: pre-filter,
/// gate, rolling-resistance model) with the thesis's defaults, and the bus signals they need.

#include <vector>

#include "core/signal_snapshot.hpp"
#include "estimators/estimator_parameters.hpp"
#include "estimators/kinematic_grade_regression.hpp"

namespace wb {

/// The measurement model's parameters: filter_cutoff_hz (4), speed_period_s (0.02),
/// accel_period_s (0.1), min_speed_kmh (40), settle_s (0), rolling_resistance_per_kmh (1/160).
std::vector<ParameterSpec> kinematic_regression_parameters();

/// The options those parameters give (km/h converted to m/s), not yet validated.
KinematicGradeRegression::Options kinematic_regression_options(const EstimatorParameters& parameters);

/// The signals: wheel_speed; motor_torque or actual_engine_torque; longitudinal_accel; brake_switch.
std::vector<std::vector<SignalName>> kinematic_regression_needs();

}  // namespace wb
