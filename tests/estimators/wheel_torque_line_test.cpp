#include "estimators/wheel_torque_line.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/error.hpp"
#include "tests/estimators/truck_signal_simulator.hpp"

using wb::LinePoint;
using wb::SignalSnapshot;
using wb::WheelTorqueLine;

namespace {

/// A bus of front axle speed (10 Hz), actual and friction torque (50 Hz, 4 Hz), gear (10 Hz) and
/// driveline engaged (100 Hz).
struct Bus {
  wb::SignalSet set;
  std::size_t speed, shaft, torque, friction, gear, engaged;
  Bus()
      : speed(set.add(wb::bus_signal::kFrontAxleSpeed)),
        shaft(set.add(wb::bus_signal::kOutputShaftSpeed)),
        torque(set.add(wb::bus_signal::kActualEngineTorque)),
        friction(set.add(wb::bus_signal::kNominalFrictionTorque)),
        gear(set.add(wb::bus_signal::kCurrentGear)),
        engaged(set.add(wb::bus_signal::kDrivelineEngaged)) {}
};

/// The truck without drag, so y is constant when the torque is.
wb::NominalVehicle no_drag_truck() {
  wb::NominalVehicle v = wb::test::truck_4x2_19t();
  v.drag_area_m2 = 0.0;
  return v;
}

/// Drives `line` with v(t) = 5 + a·t, a net torque of `torque_nm` (friction 10 % of T_ref) and
/// gear(t) for duration_s; returns every point.
std::vector<LinePoint> drive(WheelTorqueLine& line, const Bus& bus, double a, double torque_nm,
                             const std::function<int(double)>& gear, double duration_s, double t_ref,
                             const std::function<bool(double)>& speed_nan = [](double) { return false; }) {
  SignalSnapshot snap(bus.set.size());
  std::vector<LinePoint> points;
  for (std::int64_t ms = 0; ms <= static_cast<std::int64_t>(duration_s * 1000.0); ++ms) {
    const double t = static_cast<double>(ms) * 1e-3;
    const double v = 5.0 + a * t;
    bool sent = false;
    if (ms % 100 == 30) {
      snap.set(bus.speed, speed_nan(t) ? std::nan("") : v, t);
      sent = true;
    }
    if (ms % 10 == 4) {
      snap.set(bus.shaft, v / 0.5 * 5.43, t);  // ω_t = v/r_w·i_0
      snap.set(bus.engaged, gear(t) > 0 ? 1.0 : 0.0, t);
      sent = true;
    }
    if (ms % 20 == 7) {
      snap.set(bus.torque, gear(t) > 0 ? torque_nm / t_ref + 0.1 : 0.1, t);
      sent = true;
    }
    if (ms % 250 == 11) {
      snap.set(bus.friction, 0.1, t);
      sent = true;
    }
    if (ms % 100 == 50) {
      snap.set(bus.gear, gear(t), t);
      sent = true;
    }
    if (!sent) continue;
    line.update(t, snap);
    points.insert(points.end(), line.points().begin(), line.points().end());
  }
  return points;
}

}  // namespace

TEST_CASE("WheelTorqueLine: invalid options and missing signals", "[wheel_torque_line]") {
  const Bus bus;
  const wb::NominalVehicle truck = wb::test::truck_4x2_19t();
  WheelTorqueLine::Options o;
  o.filter_cutoff_hz = 60.0;
  CHECK_THROWS_AS(WheelTorqueLine(truck, bus.set, o), wb::InputError);
  o = WheelTorqueLine::Options{};
  o.max_gap_s = 0.005;  // not more than the grid period
  CHECK_THROWS_AS(WheelTorqueLine(truck, bus.set, o), wb::InputError);
  o = WheelTorqueLine::Options{};
  o.speed_source = WheelTorqueLine::SpeedSource::kWheelBased;  // this bus has no CCVS1
  CHECK_THROWS_WITH(WheelTorqueLine(truck, bus.set, o), Catch::Contains("wheel_speed"));
}

TEST_CASE("WheelTorqueLine: a constant acceleration in gear gives the closed-form point", "[wheel_torque_line]") {
  // v = 5 + 0.4·t, linear, so the 100 Hz resampling and the symmetric difference (eq. 5.2) are
  // exact: x = a/r_w = 0.8 rad/s² and, without drag, y = M_c·K_g·η − K_g²·(J_e + J_gb)·x at every
  // point once the (unit-gain) Butterworth has nothing to forget: it starts in its steady state.
  const Bus bus;
  const wb::NominalVehicle truck = no_drag_truck();
  const double torque = 420.0;  // 0.6·T_ref: SPN 513 carries it exactly here (no codec)
  for (const auto source : {WheelTorqueLine::SpeedSource::kFrontAxle, WheelTorqueLine::SpeedSource::kOutputShaft}) {
    WheelTorqueLine::Options o;
    o.speed_source = source;
    WheelTorqueLine line(truck, bus.set, o);
    const std::vector<LinePoint> points = drive(line, bus, 0.4, torque, [](double) { return 3; }, 10.0, 700.0);
    REQUIRE(points.size() > 900);  // 100 Hz, less the lag and the start
    const double k = truck.overall_ratio(3);
    const double y = torque * k * truck.driveline_efficiency(3) -
                     k * k * (truck.prime_mover_inertia_kgm2 + truck.gearbox_inertia_kgm2) * 0.8;
    for (const LinePoint& p : points) {
      CHECK(p.x == Approx(0.8).epsilon(1e-9));
      CHECK(p.y == Approx(y).epsilon(1e-9));
      CHECK(p.engaged);
      CHECK(p.gear == 3);
      CHECK(p.net_torque_nm == Approx(torque).epsilon(1e-12));
    }
    // grid instants 10 ms apart, processed at least resample_lag_s behind the newest frame
    CHECK(points[1].t_s - points[0].t_s == Approx(0.01));
    CHECK(points.back().t_s <= 10.0 - o.resample_lag_s + 1e-9);
    CHECK(points.back().usable);
    CHECK_FALSE(points.front().usable);  // within settle_s of the start
  }
}

TEST_CASE("WheelTorqueLine: neutral, gear validity and a hole in the speed", "[wheel_torque_line]") {
  const Bus bus;
  const wb::NominalVehicle truck = no_drag_truck();
  WheelTorqueLine line(truck, bus.set, WheelTorqueLine::Options{});
  const auto gear = [](double t) { return t < 4.0 ? 3 : (t < 6.0 ? 0 : 4); };
  const auto hole = [](double t) { return t > 8.0 && t < 8.05; };  // one NaN speed frame at 8.03 s
  const std::vector<LinePoint> points = drive(line, bus, -0.1, 300.0, gear, 10.0, 700.0, hole);
  bool seen_neutral = false;
  for (const LinePoint& p : points) {
    if (p.t_s > 4.02 && p.t_s < 5.99) {
      CHECK_FALSE(p.engaged);
      CHECK(p.gear == 0);
      CHECK(p.x == Approx(-0.2).epsilon(1e-9));
    }
    // no drag, no torque: y = 0 in neutral, once the 3 Hz Butterworth has forgotten the gear's
    // y (its step response decays as e^(−ζ·ω_c·t), e^(−20) after 1.5 s)
    if (p.t_s > 5.5 && p.t_s < 5.99) {
      seen_neutral = true;
      CHECK(p.y == Approx(0.0).margin(1e-4));
    }
    // the gear-validity timer: time since (gear, engaged) last changed; after neutral the engaged
    // gear is known once ETC1 says engaged and ETC2 (10 Hz, at 6.05 s) names the gear
    if (p.t_s > 3.0 && p.t_s < 3.9) CHECK(p.validity_s > 2.5);
    if (p.t_s > 6.2 && p.t_s < 7.9) CHECK(p.validity_s == Approx(p.t_s - 6.05).margin(0.011));
    // the NaN restarts the chain: no point for the grid instants it touches, none usable for settle_s
    if (p.t_s > 7.93 && p.t_s < 8.13) FAIL("a point from a grid instant next to the NaN frame");
    if (p.t_s > 8.13 && p.t_s < 8.55) CHECK_FALSE(p.usable);
  }
  CHECK(seen_neutral);
  CHECK(line.restart_count() == 2);  // at the start, before the gear's first frame (50 ms), and at the hole
}
