#include "estimators/mlp_trainers.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "core/error.hpp"
#include "core/random_stream.hpp"

namespace wb {
namespace {

constexpr int kMaxHidden = Mlp::kMaxHidden;
constexpr int kMaxInputs = Mlp::kMaxInputs;

void check(bool ok, const char* key, double value, const char* range) {
  require_input(ok, std::string("GA-BP network: ") + key + " = " + std::to_string(value) + " is outside " + range);
}

// A uniform double in [0, 1) from the generator's 53 high bits: the same on every standard library
// (std::uniform_real_distribution is not).
double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

}  // namespace

void MlpBackpropOptions::validate() const {
  check(epochs >= 0, "epochs", epochs, "[0, inf)");
  check(std::isfinite(learning_rate) && learning_rate > 0.0, "learning_rate", learning_rate, "(0, inf)");
  check(std::isfinite(rate_increase) && rate_increase >= 1.0, "rate_increase", rate_increase, "[1, inf)");
  check(std::isfinite(rate_decrease) && rate_decrease > 0.0 && rate_decrease < 1.0, "rate_decrease", rate_decrease,
        "(0, 1)");
  check(std::isfinite(max_error_increase) && max_error_increase >= 1.0, "max_error_increase", max_error_increase,
        "[1, inf)");
  check(std::isfinite(goal_error) && goal_error >= 0.0, "goal_error", goal_error, "[0, inf)");
}

void MlpGaOptions::validate() const {
  check(generations >= 0, "generations", generations, "[0, inf)");
  check(population >= 2, "population", population, "[2, inf)");
  check(std::isfinite(crossover) && crossover >= 0.0 && crossover <= 1.0, "crossover", crossover, "[0, 1]");
  check(std::isfinite(mutation) && mutation >= 0.0 && mutation <= 1.0, "mutation", mutation, "[0, 1]");
  check(std::isfinite(gene_bound) && gene_bound > 0.0, "gene_bound", gene_bound, "(0, inf)");
}

void MlpAdamOptions::validate() const {
  require_input(hidden >= 1 && hidden <= kMaxHidden, "mlp training: hidden = " + std::to_string(hidden) + " is outside [1, 100000]");
  require_input(epochs >= 1, "mlp training: epochs = " + std::to_string(epochs) + " must be >= 1");
  require_input(batch_size >= 1, "mlp training: batch_size = " + std::to_string(batch_size) + " must be >= 1");
  require_input(std::isfinite(learning_rate) && learning_rate > 0.0,
                "mlp training: learning_rate = " + std::to_string(learning_rate) + " must be > 0");
}

void initialise_mlp_randomly(Mlp& net, double bound, std::uint64_t seed) {
  RandomStream rng(seed);
  Eigen::VectorXd g(net.gene_count());
  for (Eigen::Index k = 0; k < g.size(); ++k) g(k) = bound * (2.0 * rng.uniform() - 1.0);
  net.set_genes(g);
}

double initialise_mlp_by_ga(Mlp& net, const Eigen::MatrixXd& x, const Eigen::VectorXd& y, const MlpGaOptions& o,
                            std::uint64_t seed) {
  o.validate();
  const Mlp::Samples z = net.scaled_inputs(x);
  const Eigen::RowVectorXd t = net.scaled_targets(y);
  RandomStream rng(seed);
  const int n = net.gene_count();
  const auto fitness = [&](const Eigen::VectorXd& g) {
    net.set_genes(g);
    const double e = net.scaled_error(z, t);
    return std::isfinite(e) ? e : std::numeric_limits<double>::infinity();
  };
  std::vector<Eigen::VectorXd> population(static_cast<std::size_t>(o.population), Eigen::VectorXd(n));
  std::vector<double> errors(population.size());
  for (std::size_t p = 0; p < population.size(); ++p) {
    for (int k = 0; k < n; ++k) population[p](k) = o.gene_bound * (2.0 * rng.uniform() - 1.0);
    errors[p] = fitness(population[p]);
  }
  const auto pick = [&](std::size_t count) { return std::min(count - 1, static_cast<std::size_t>(rng.uniform() * static_cast<double>(count))); };
  const auto tournament = [&]() -> const Eigen::VectorXd& {
    const std::size_t a = pick(population.size()), b = pick(population.size());
    return errors[a] <= errors[b] ? population[a] : population[b];
  };
  const auto mutate = [&](Eigen::VectorXd& g) {
    for (int k = 0; k < n; ++k) {
      if (rng.uniform() < o.mutation) g(k) = std::clamp(g(k) + rng.normal(o.gene_bound / 3.0), -o.gene_bound, o.gene_bound);
    }
  };
  const auto best_index = [&]() {
    return static_cast<std::size_t>(std::min_element(errors.begin(), errors.end()) - errors.begin());
  };
  for (int generation = 0; generation < o.generations; ++generation) {
    std::vector<Eigen::VectorXd> next{population[best_index()]};  // elitism
    while (next.size() < population.size()) {
      Eigen::VectorXd a = tournament();
      Eigen::VectorXd b = tournament();
      if (rng.uniform() < o.crossover) {
        const double alpha = rng.uniform();
        Eigen::VectorXd c = alpha * a + (1.0 - alpha) * b;
        b = (1.0 - alpha) * a + alpha * b;
        a = std::move(c);
      }
      mutate(a);
      mutate(b);
      next.push_back(std::move(a));
      if (next.size() < population.size()) next.push_back(std::move(b));
    }
    population = std::move(next);
    for (std::size_t p = 0; p < population.size(); ++p) errors[p] = fitness(population[p]);
  }
  const std::size_t best = best_index();
  net.set_genes(population[best]);
  return errors[best];
}

MlpBackpropResult train_mlp_by_backprop(Mlp& net, const Eigen::MatrixXd& x, const Eigen::VectorXd& y,
                                        const MlpBackpropOptions& o) {
  o.validate();
  const Mlp::Samples z = net.scaled_inputs(x);
  const Eigen::RowVectorXd t = net.scaled_targets(y);
  const double count = static_cast<double>(t.size());
  Mlp::Samples a(net.hidden(), z.cols());
  Eigen::RowVectorXd out(z.cols());
  MlpBackpropResult result;
  double e = net.scaled_error(z, t);
  result.initial_error = e;
  double rate = o.learning_rate;
  for (int epoch = 0; epoch < o.epochs && e > o.goal_error; ++epoch) {
    ++result.epochs;
    // Gradient of E (eqs. 14–17): δ_out = (ŷ − y)/N, back-propagated by the network.
    net.forward(z, a, out);
    const Eigen::RowVectorXd d_out = (out - t) / count;
    const Eigen::VectorXd old = net.genes();
    net.descend(z, a, d_out, rate);
    const double e_new = net.scaled_error(z, t);
    if (!std::isfinite(e_new) || e_new > o.max_error_increase * e) {  // eq. 18 as read: undo, halve
      net.set_genes(old);
      rate *= o.rate_decrease;
      continue;
    }
    if (e_new < e) rate *= o.rate_increase;
    e = e_new;
  }
  result.final_error = e;
  return result;
}

Mlp train_mlp_by_adam(const Eigen::MatrixXd& x, const Eigen::VectorXd& y, const MlpAdamOptions& o, Mlp::Names names) {
  o.validate();
  const Eigen::Index n = x.rows(), d = x.cols(), h = o.hidden;
  require_input(n >= 2 && y.size() == n, "mlp training: needs at least two samples, one target each");
  require_input(d >= 1 && d <= kMaxInputs, "mlp training: needs 1 to 1000 inputs");
  require_input(x.allFinite() && y.allFinite(), "mlp training: the data holds a NaN or an infinity");

  Mlp net(static_cast<int>(d), o.hidden, Mlp::Activation::kRelu, Mlp::Scaling::kStandardise);
  net.set_names(std::move(names));
  net.fit_scaling(x, y);
  const Mlp::Samples z = net.scaled_inputs(x);  // one sample a column
  const Eigen::RowVectorXd target = net.scaled_targets(y);

  std::mt19937_64 rng(o.seed);
  const double a1 = std::sqrt(6.0 / static_cast<double>(d));      // He uniform for ReLU
  const double a2 = std::sqrt(6.0 / static_cast<double>(h + 1));  // Glorot uniform, linear output
  Eigen::MatrixXd w1(h, d);
  for (Eigen::Index i = 0; i < h; ++i) {
    for (Eigen::Index j = 0; j < d; ++j) w1(i, j) = a1 * (2.0 * uniform01(rng) - 1.0);
  }
  Eigen::VectorXd w2(h);
  for (Eigen::Index i = 0; i < h; ++i) w2(i) = a2 * (2.0 * uniform01(rng) - 1.0);
  net.set_weights(w1, Eigen::VectorXd::Zero(h), w2, 0.0);

  // Adam on the weights as one vector (Mlp::genes()), moments alike
  const Eigen::Index genes = net.gene_count();
  Eigen::VectorXd mom = Eigen::VectorXd::Zero(genes), vel = mom;
  constexpr double kBeta1 = 0.9, kBeta2 = 0.999, kEps = 1e-8;
  double beta1_t = 1.0, beta2_t = 1.0;

  std::vector<Eigen::Index> order(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) order[static_cast<std::size_t>(i)] = i;
  const Eigen::Index batch = std::min<Eigen::Index>(o.batch_size, n);
  Eigen::MatrixXd zb(d, batch), hid(h, batch);
  Eigen::RowVectorXd tb(batch), out(batch), dout(batch);

  for (int epoch = 0; epoch < o.epochs; ++epoch) {
    for (Eigen::Index i = n - 1; i > 0; --i) {  // Fisher–Yates
      const auto j = static_cast<Eigen::Index>(uniform01(rng) * static_cast<double>(i + 1));
      std::swap(order[static_cast<std::size_t>(i)], order[static_cast<std::size_t>(std::min(j, i))]);
    }
    for (Eigen::Index start = 0; start < n; start += batch) {
      const Eigen::Index b = std::min(batch, n - start);
      for (Eigen::Index k = 0; k < b; ++k) {
        const Eigen::Index s = order[static_cast<std::size_t>(start + k)];
        zb.col(k) = z.col(s);
        tb(k) = target(s);
      }
      auto zk = zb.leftCols(b);
      auto hk = hid.leftCols(b);
      auto ok = out.head(b);
      net.forward(zk, hk, ok);
      // d(mean squared error)/d(output)
      auto dk = dout.head(b);
      dk = (2.0 / static_cast<double>(b)) * (ok - tb.head(b));
      const Eigen::VectorXd grad = net.genes_of(net.backprop(zk, hk, dk));

      beta1_t *= kBeta1;
      beta2_t *= kBeta2;
      const double step = o.learning_rate * std::sqrt(1.0 - beta2_t) / (1.0 - beta1_t);
      Eigen::VectorXd param = net.genes();
      mom = kBeta1 * mom + (1.0 - kBeta1) * grad;
      // the weights' second moments as (1 − β2)·g², b2's (the last gene) as ((1 − β2)·g)·g: the
      // roundings the trainer has always had, so its weights stay bit for bit
      const double g_b2 = grad(genes - 1), v_b2 = vel(genes - 1);
      vel = kBeta2 * vel + (1.0 - kBeta2) * grad.cwiseProduct(grad);
      vel(genes - 1) = kBeta2 * v_b2 + (1.0 - kBeta2) * g_b2 * g_b2;
      param.array() -= step * mom.array() / (vel.array().sqrt() + kEps);
      net.set_genes(param);
    }
  }
  return net;
}

}  // namespace wb
