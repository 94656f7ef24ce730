// The MLP of [RTME 2023] step 2: the regressor and its trainer fit a known function, deterministically;
// its weights file reads back to the same predictions and is refused with file, line, key and shape
// when malformed; the `mlp` estimator predicts from the trip's filtered rows.

#include "estimators/mlp.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <sstream>

#include "can/message_catalog.hpp"
#include "core/error.hpp"
#include "core/units.hpp"
#include "estimators/estimator_registry.hpp"
#include "estimators/mlp_mass.hpp"
#include "estimators/mlp_trainers.hpp"
#include "tests/estimators/truck_signal_simulator.hpp"
#include "tests/support/temp_dir.hpp"

namespace wb {
namespace {

using Catch::Matchers::Contains;

// y = sin(x1) + 0.5·x2² − 0.3·x3 on [−2, 2]³ (std ≈ 0.9)
double known(double a, double b, double c) { return std::sin(a) + 0.5 * b * b - 0.3 * c; }

void sample(int n, std::uint64_t seed, Eigen::MatrixXd& x, Eigen::VectorXd& y) {
  std::mt19937_64 rng(seed);
  x.resize(n, 3);
  y.resize(n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < 3; ++j) x(i, j) = -2.0 + 4.0 * static_cast<double>(rng() >> 11) * 0x1.0p-53;
    y(i) = known(x(i, 0), x(i, 1), x(i, 2));
  }
}

Mlp::Names names3() { return {{"a", "b", "c"}, "y"}; }

MlpAdamOptions small_training() {
  MlpAdamOptions t;
  t.hidden = 32;
  t.epochs = 150;
  t.batch_size = 32;
  t.learning_rate = 3e-3;
  return t;
}

TEST_CASE("the MLP fits a known smooth function of three inputs", "[mlp]") {
  Eigen::MatrixXd x, xt;
  Eigen::VectorXd y, yt;
  sample(2000, 1, x, y);
  sample(500, 2, xt, yt);  // held out
  const Mlp m = train_mlp_by_adam(x, y, small_training(), names3());
  const double rmse = std::sqrt((m.predict_rows(xt) - yt).squaredNorm() / 500.0);
  // 32 ReLU units make a piecewise-linear surface; with the target's std ≈ 0.9, an RMSE below 0.1
  // (R² > 0.99) says the function was learnt, not its mean (a constant would give 0.9).
  CHECK(rmse < 0.1);
}

TEST_CASE("MLP training is deterministic by its seed, and its weights file reads back exactly", "[mlp]") {
  Eigen::MatrixXd x;
  Eigen::VectorXd y;
  sample(300, 3, x, y);
  MlpAdamOptions t = small_training();
  t.epochs = 5;
  const Mlp a = train_mlp_by_adam(x, y, t, names3());
  const Mlp b = train_mlp_by_adam(x, y, t, names3());
  CHECK((a.predict_rows(x) - b.predict_rows(x)).cwiseAbs().maxCoeff() == 0.0);
  t.seed = 2;
  const Mlp c = train_mlp_by_adam(x, y, t, names3());
  CHECK((a.predict_rows(x) - c.predict_rows(x)).cwiseAbs().maxCoeff() > 0.0);
  std::stringstream file;
  a.write(file);
  const Mlp r = Mlp::read(file, "w.txt");
  CHECK((a.predict_rows(x) - r.predict_rows(x)).cwiseAbs().maxCoeff() == 0.0);
  CHECK(r.names().inputs == names3().inputs);
  CHECK(r.names().target == "y");
  // a constant input (one vehicle model) is scaled by 1, not by 0
  x.col(1).setConstant(19000.0);
  const Mlp k = train_mlp_by_adam(x, y, t, names3());
  CHECK(k.predict_rows(x).allFinite());
}

/// A valid 2-input, 1-unit file, as text, line by line.
const char* const kTiny =
    "weighbridge_mlp 1\n"   // 1
    "inputs p q\n"          // 2
    "target y\n"            // 3
    "hidden 2\n"            // 4
    "input_mean 0 0\n"      // 5
    "input_std 1 1\n"       // 6
    "output_mean 0\n"       // 7
    "output_std 1\n"        // 8
    "w1 1 0\n"              // 9
    "w1 0 1\n"              // 10
    "b1 0 0\n"              // 11
    "w2 1 1\n"              // 12
    "b2 0.5\n";             // 13

std::string replace_line(int line, const std::string& text) {
  std::istringstream in(kTiny);
  std::string out, l;
  for (int i = 1; std::getline(in, l); ++i) out += (i == line ? text : l) + (text.empty() && i == line ? "" : "\n");
  return out;
}

TEST_CASE("a malformed weights file is refused with its line, key and the shape expected", "[mlp]") {
  std::istringstream ok(kTiny);
  const Mlp m = Mlp::read(ok, "w.txt");
  Eigen::Vector2d x(2.0, -3.0);
  CHECK(m.predict(x) == 2.5);  // relu(2) + relu(−3) + 0.5
  const auto refused = [](const std::string& text) {
    std::istringstream in(text);
    try {
      Mlp::read(in, "w.txt");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  CHECK_THAT(refused(replace_line(9, "w1 1")), Contains("w.txt:9: key 'w1': expected 2 numbers (one per input), row 1 of 2, found 1 value"));
  CHECK_THAT(refused(replace_line(12, "w2 1 x")), Contains("w.txt:12: key 'w2': 'x' is not a finite number; expected 2 numbers (one per hidden unit)"));
  CHECK_THAT(refused(replace_line(6, "input_std 1 0")), Contains("w.txt:6: key 'input_std'"));
  CHECK_THAT(refused(replace_line(4, "hidden 0")), Contains("w.txt:4: key 'hidden': expected one whole number in [1, 100000]"));
  CHECK_THAT(refused(replace_line(13, "")), Contains("w.txt:13: key 'b2': expected 'b2' (one number), found the end of the file"));
  CHECK_THAT(refused(replace_line(11, "w2 0 0")), Contains("w.txt:11: key 'b1': expected 'b1'"));
  CHECK_THAT(refused(std::string(kTiny) + "extra 1\n"), Contains("key 'b2': expected the end of the file"));
  CHECK_THAT(refused(replace_line(7, "output_mean nan")), Contains("not a finite number"));
  CHECK_THAT(refused("{\"json\": true}\n"), Contains("w.txt:1: key 'weighbridge_mlp'"));
  CHECK_THAT(refused(""), Contains("found the end of the file"));
}

// --- the estimator on a synthetic bus: steady cruise, as in telematics_zscore_test.cpp ---------

/// A weights file whose network answers ln(mass_kg) whatever the inputs.
std::string constant_weights(double mass_kg) {
  std::ostringstream s;
  s.precision(17);
  s << "weighbridge_mlp 1\ninputs engine_speed_rpm wheel_speed_kmh torque_pct gvw_kg grade_pct\ntarget log_mass_kg\n"
       "hidden 1\ninput_mean 0 0 0 0 0\ninput_std 1 1 1 1 1\noutput_mean "
    << std::log(mass_kg) << "\noutput_std 1\nw1 0 0 0 0 0\nb1 0\nw2 0\nb2 0\n";
  return s.str();
}

TEST_CASE("the mlp estimator predicts once the trip has five filtered rows, and refuses unfit weights", "[mlp]") {
  const NominalVehicle truck = test::truck_4x2_19t();
  const SignalSet& signals = message_catalog("j1939_truck_gnss").signals();
  test::TempDir dir;
  EstimatorParameters p;
  p.set("weights_file", dir.write("w.txt", constant_weights(12345.0)));
  auto est = make_estimator("mlp", "mlp", p, truck, signals);
  SignalSnapshot bus(signals.size());
  const auto set = [&](SignalName s, double v, double t) { bus.set(signals.find(s), v, t); };
  // 60 km/h in 6th on 0.75 %, 70 % torque: every gate open; GNSS each second
  const double v = 60.0 * kKmhToMps;
  double alt = 100.0, lon = 11.0;
  for (int k = 1; k <= 1000; ++k) {
    const double t = 0.01 * k;
    if (k % 10 == 0) {
      set(bus_signal::kWheelSpeed, v, t);
      set(bus_signal::kEngineSpeed, v * truck.overall_ratio(6) / truck.wheel_radius_m, t);
      set(bus_signal::kActualEngineTorque, 0.70, t);
      set(bus_signal::kNominalFrictionTorque, 0.08, t);
      set(bus_signal::kCurrentGear, 6, t);
      set(bus_signal::kBrakeSwitch, 0, t);
      set(bus_signal::kClutchSwitch, k < 800 ? 0 : std::nan(""), t);  // then NaN frames: no more rows
    }
    alt += 0.0075 * v * 0.01;
    lon += v * 0.01 / (kEarthRadiusM * std::cos(48.0 * kDegToRad)) / kDegToRad;
    if (k % 100 == 50) {
      set(bus_signal::kGnssAltitude, alt, t);
      set(bus_signal::kGnssLatitude, 48.0, t);
      set(bus_signal::kGnssLongitude, lon, t);
    }
    est->update(t, bus);
    if (k == 400) CHECK_FALSE(est->estimate().mass_kg.valid);  // rows 1..3 are samples: 3 < 5
  }
  CHECK(est->estimate().mass_kg.valid);
  CHECK(est->estimate().mass_kg.value == Approx(12345.0).epsilon(1e-12));

  p.set("weights_file", dir.write("bad.txt", "weighbridge_mlp 1\ninputs a b\n"));
  CHECK_THROWS_WITH(make_estimator("mlp", "mlp", p, truck, signals), Contains("bad.txt:3: key 'target'"));
  std::string other = constant_weights(1.0);
  other.replace(other.find("grade_pct"), 9, "grade");
  p.set("weights_file", dir.write("other.txt", other));
  CHECK_THROWS_WITH(make_estimator("mlp", "mlp", p, truck, signals), Contains("needs the inputs"));
  p.set("weights_file", dir.file("missing.txt"));
  CHECK_THROWS_WITH(make_estimator("mlp", "mlp", p, truck, signals), Contains("cannot open the weights file"));
  CHECK_THROWS_WITH(make_estimator("mlp", "mlp", EstimatorParameters{}, truck, signals), Contains("weights_file is required"));
}

}  // namespace
}  // namespace wb
