// Mlp as the GA–BP network of [Jia 2023] §4: tanh, min-max, its GA and BP (estimators/mlp.hpp,
// estimators/mlp_trainers.hpp).

#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <vector>

#include "core/error.hpp"
#include "estimators/mlp.hpp"
#include "estimators/mlp_trainers.hpp"

namespace wb {
namespace {

/// A smooth map of four inputs, on a grid: what a torque map over (n_e, n'_e, β, β') is like.
struct Data {
  Eigen::MatrixXd x;
  Eigen::VectorXd y;
};

Data smooth_data() {
  Data d;
  const int n = 400;
  d.x.resize(n, 4);
  d.y.resize(n);
  for (int k = 0; k < n; ++k) {
    const double a = 100.0 + 150.0 * (k % 20) / 19.0;  // like an engine speed [rad/s]
    const double b = 0.1 + 0.8 * (k / 20) / 19.0;      // like a pedal [-]
    const double c = std::sin(0.37 * k);               // a rate
    const double e = std::cos(0.11 * k);
    d.x.row(k) << a, c, b, e;
    d.y(k) = 2000.0 * b * (1.0 - std::pow((a - 180.0) / 200.0, 2)) + 20.0 * c;  // [N·m]
  }
  return d;
}

}  // namespace

TEST_CASE("Mlp: a 4-10-1 network has the seed's 61 genes, which round-trip", "[mlp]") {
  Mlp net(4, 10, Mlp::Activation::kTanh, Mlp::Scaling::kMinMax);
  CHECK(net.gene_count() == 61);  // [Jia 2023] §4: 4·10 + 10 + 10·1 + 1
  Eigen::VectorXd g(61);
  for (int k = 0; k < 61; ++k) g(k) = 0.01 * k - 0.3;
  net.set_genes(g);
  CHECK(net.genes() == g);
  CHECK_THROWS_AS(Mlp(0, 10, Mlp::Activation::kTanh, Mlp::Scaling::kMinMax), InputError);
  MlpBackpropOptions bad;
  bad.rate_decrease = 1.5;
  CHECK_THROWS_AS(bad.validate(), InputError);
  MlpGaOptions bad_ga;
  bad_ga.population = 1;
  CHECK_THROWS_AS(bad_ga.validate(), InputError);
}

TEST_CASE("Mlp: a hand-computed forward pass", "[mlp]") {
  // One input, one hidden neuron: x ∈ [0, 2] → x_n = x − 1; y ∈ [10, 30] → ŷ = 10 + (y_n + 1)·10.
  Mlp net(1, 1, Mlp::Activation::kTanh, Mlp::Scaling::kMinMax);
  Eigen::MatrixXd x(2, 1);
  x << 0.0, 2.0;
  Eigen::VectorXd y(2);
  y << 10.0, 30.0;
  net.fit_scaling(x, y);
  Eigen::VectorXd g(4);
  g << 0.5, 0.1, 2.0, -0.2;  // w1, b1, w2, b2
  net.set_genes(g);
  Eigen::VectorXd in(1);
  in << 1.5;
  const double yn = 2.0 * std::tanh(0.5 * 0.5 + 0.1) - 0.2;
  CHECK(net.predict(in) == Approx(10.0 + (yn + 1.0) * 10.0).epsilon(1e-14));
}

TEST_CASE("Mlp: GA then BP fits a smooth map, the same for the same seed", "[mlp]") {
  const Data d = smooth_data();
  const auto fit = [&](std::uint64_t seed) {
    Mlp net(4, 10, Mlp::Activation::kTanh, Mlp::Scaling::kMinMax);
    net.fit_scaling(d.x, d.y);
    initialise_mlp_by_ga(net, d.x, d.y, MlpGaOptions{}, seed);
    MlpBackpropOptions o;
    o.epochs = 1500;
    train_mlp_by_backprop(net, d.x, d.y, o);
    return net;
  };
  const Mlp a = fit(7);
  const Mlp b = fit(7);
  const Mlp c = fit(8);
  CHECK(a.genes() == b.genes());  // deterministic
  CHECK(a.genes() != c.genes());
  // R² of the fit (eq. 20) on the training data: the map is smooth, 10 neurons are plenty.
  double sse = 0.0, sst = 0.0;
  const double mean = d.y.mean();
  for (Eigen::Index k = 0; k < d.y.size(); ++k) {
    const double e = a.predict(d.x.row(k).transpose()) - d.y(k);
    sse += e * e;
    sst += (d.y(k) - mean) * (d.y(k) - mean);
  }
  CHECK(1.0 - sse / sst > 0.98);
}

TEST_CASE("Mlp: the GA starts BP lower than random weights do", "[mlp]") {
  // [Jia 2023]'s claim C2 in its weakest form: the GA's best of 5 × 30 chromosomes starts BP with a
  // lower error than the median of random starts in the same bounds (here over 9 seeds).
  const Data d = smooth_data();
  std::vector<double> random_errors;
  for (std::uint64_t seed = 1; seed <= 9; ++seed) {
    Mlp net(4, 10, Mlp::Activation::kTanh, Mlp::Scaling::kMinMax);
    net.fit_scaling(d.x, d.y);
    initialise_mlp_randomly(net, 3.0, seed);
    random_errors.push_back(net.error(d.x, d.y));
  }
  std::sort(random_errors.begin(), random_errors.end());
  Mlp net(4, 10, Mlp::Activation::kTanh, Mlp::Scaling::kMinMax);
  net.fit_scaling(d.x, d.y);
  const double ga = initialise_mlp_by_ga(net, d.x, d.y, MlpGaOptions{}, 1);
  CHECK(ga == Approx(net.error(d.x, d.y)));
  CHECK(ga < random_errors[4]);
}

TEST_CASE("Mlp: BP with the adaptive rate never ends above where it began", "[mlp]") {
  // Eq. 18 as read: an epoch raising the error by more than 4 % is undone, so the error can only
  // creep up by at most 4 % per epoch, and a large first rate is halved until it works.
  const Data d = smooth_data();
  Mlp net(4, 10, Mlp::Activation::kTanh, Mlp::Scaling::kMinMax);
  net.fit_scaling(d.x, d.y);
  initialise_mlp_randomly(net, 1.0, 3);
  MlpBackpropOptions o;
  o.learning_rate = 50.0;  // far too large: the first epochs are undone
  o.epochs = 200;
  const MlpBackpropResult r = train_mlp_by_backprop(net, d.x, d.y, o);
  CHECK(r.epochs == 200);
  CHECK(std::isfinite(r.final_error));
  CHECK(r.final_error < r.initial_error);
}

}  // namespace wb
