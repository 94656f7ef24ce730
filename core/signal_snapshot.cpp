#include "core/signal_snapshot.hpp"

#include "core/error.hpp"

namespace wb {

std::string_view signal_name(SignalId id) {
  switch (id) {
    case SignalId::kWheelSpeed: return "wheel_speed";
    case SignalId::kEngineSpeed: return "engine_speed";
    case SignalId::kActualEngineTorque: return "actual_engine_torque";
    case SignalId::kNominalFrictionTorque: return "nominal_friction_torque";
    case SignalId::kAcceleratorPedal: return "accelerator_pedal";
    case SignalId::kBrakeSwitch: return "brake_switch";
    case SignalId::kClutchSwitch: return "clutch_switch";
    case SignalId::kCurrentGear: return "current_gear";
    case SignalId::kMotorTorque: return "motor_torque";
    case SignalId::kVehicleSpeed: return "vehicle_speed";
    case SignalId::kLongitudinalAccel: return "longitudinal_accel";
    case SignalId::kCount: break;
  }
  WB_CHECK(false, "signal id out of range");
}

}  // namespace wb
