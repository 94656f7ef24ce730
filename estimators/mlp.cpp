#include "estimators/mlp.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "core/error.hpp"
#include "core/random_stream.hpp"

namespace wb {
namespace {

void check(bool ok, const char* key, double value, const char* range) {
  require_input(ok, std::string("GA-BP network: ") + key + " = " + std::to_string(value) + " is outside " + range);
}

// Maps v from [min, min + span] to [−1, 1]; a constant (span 0) to 0.
double to_unit(double v, double min, double span) { return span > 0.0 ? 2.0 * (v - min) / span - 1.0 : 0.0; }

}  // namespace

void Mlp::TrainOptions::validate() const {
  check(epochs >= 0, "epochs", epochs, "[0, inf)");
  check(std::isfinite(learning_rate) && learning_rate > 0.0, "learning_rate", learning_rate, "(0, inf)");
  check(std::isfinite(rate_increase) && rate_increase >= 1.0, "rate_increase", rate_increase, "[1, inf)");
  check(std::isfinite(rate_decrease) && rate_decrease > 0.0 && rate_decrease < 1.0, "rate_decrease", rate_decrease,
        "(0, 1)");
  check(std::isfinite(max_error_increase) && max_error_increase >= 1.0, "max_error_increase", max_error_increase,
        "[1, inf)");
  check(std::isfinite(goal_error) && goal_error >= 0.0, "goal_error", goal_error, "[0, inf)");
}

void Mlp::GaOptions::validate() const {
  check(generations >= 0, "generations", generations, "[0, inf)");
  check(population >= 2, "population", population, "[2, inf)");
  check(std::isfinite(crossover) && crossover >= 0.0 && crossover <= 1.0, "crossover", crossover, "[0, 1]");
  check(std::isfinite(mutation) && mutation >= 0.0 && mutation <= 1.0, "mutation", mutation, "[0, 1]");
  check(std::isfinite(gene_bound) && gene_bound > 0.0, "gene_bound", gene_bound, "(0, inf)");
}

Mlp::Mlp(int inputs, int hidden)
    : w1_(Eigen::MatrixXd::Zero(hidden, inputs)),
      b1_(Eigen::VectorXd::Zero(hidden)),
      w2_(Eigen::VectorXd::Zero(hidden)),
      x_min_(Eigen::VectorXd::Zero(inputs)),
      x_span_(Eigen::VectorXd::Zero(inputs)) {
  require_input(inputs >= 1 && hidden >= 1, "GA-BP network: needs at least one input and one hidden neuron");
}

Eigen::VectorXd Mlp::genes() const {
  Eigen::VectorXd g(gene_count());
  int k = 0;
  for (int j = 0; j < hidden(); ++j)
    for (int i = 0; i < inputs(); ++i) g(k++) = w1_(j, i);
  for (int j = 0; j < hidden(); ++j) g(k++) = b1_(j);
  for (int j = 0; j < hidden(); ++j) g(k++) = w2_(j);
  g(k) = b2_;
  return g;
}

void Mlp::set_genes(const Eigen::VectorXd& g) {
  WB_CHECK(g.size() == gene_count(), "GA-BP network: a chromosome of the wrong length");
  int k = 0;
  for (int j = 0; j < hidden(); ++j)
    for (int i = 0; i < inputs(); ++i) w1_(j, i) = g(k++);
  for (int j = 0; j < hidden(); ++j) b1_(j) = g(k++);
  for (int j = 0; j < hidden(); ++j) w2_(j) = g(k++);
  b2_ = g(k);
}

void Mlp::fit_normalisation(const Eigen::MatrixXd& x, const Eigen::VectorXd& y) {
  WB_CHECK(x.cols() == inputs() && x.rows() == y.size() && y.size() > 0, "GA-BP network: training data of the wrong shape");
  x_min_ = x.colwise().minCoeff().transpose();
  x_span_ = x.colwise().maxCoeff().transpose() - x_min_;
  y_min_ = y.minCoeff();
  y_span_ = y.maxCoeff() - y_min_;
}

Eigen::MatrixXd Mlp::normalised_inputs(const Eigen::MatrixXd& x) const {
  Eigen::MatrixXd xn(x.rows(), x.cols());
  for (Eigen::Index r = 0; r < x.rows(); ++r)
    for (Eigen::Index c = 0; c < x.cols(); ++c) xn(r, c) = to_unit(x(r, c), x_min_(c), x_span_(c));
  return xn;
}

Eigen::VectorXd Mlp::normalised_targets(const Eigen::VectorXd& y) const {
  Eigen::VectorXd yn(y.size());
  for (Eigen::Index r = 0; r < y.size(); ++r) yn(r) = to_unit(y(r), y_min_, y_span_);
  return yn;
}

double Mlp::predict(const Eigen::VectorXd& x) const {
  WB_CHECK(x.size() == inputs(), "GA-BP network: an input of the wrong length");
  Eigen::VectorXd xn(x.size());
  for (Eigen::Index c = 0; c < x.size(); ++c) xn(c) = to_unit(x(c), x_min_(c), x_span_(c));
  const Eigen::VectorXd a = (w1_ * xn + b1_).array().tanh().matrix();
  const double yn = w2_.dot(a) + b2_;
  return y_min_ + 0.5 * (yn + 1.0) * y_span_;
}

double Mlp::normalised_error(const Eigen::MatrixXd& xn, const Eigen::VectorXd& yn) const {
  const Eigen::MatrixXd a = ((xn * w1_.transpose()).rowwise() + b1_.transpose()).array().tanh().matrix();
  const Eigen::VectorXd e = (a * w2_).array() + b2_ - yn.array();
  return 0.5 * e.squaredNorm() / static_cast<double>(yn.size());
}

double Mlp::error(const Eigen::MatrixXd& x, const Eigen::VectorXd& y) const {
  return normalised_error(normalised_inputs(x), normalised_targets(y));
}

void Mlp::initialise_randomly(double bound, std::uint64_t seed) {
  RandomStream rng(seed);
  Eigen::VectorXd g(gene_count());
  for (Eigen::Index k = 0; k < g.size(); ++k) g(k) = bound * (2.0 * rng.uniform() - 1.0);
  set_genes(g);
}

double Mlp::initialise_by_ga(const Eigen::MatrixXd& x, const Eigen::VectorXd& y, const GaOptions& o,
                             std::uint64_t seed) {
  o.validate();
  const Eigen::MatrixXd xn = normalised_inputs(x);
  const Eigen::VectorXd yn = normalised_targets(y);
  RandomStream rng(seed);
  const int n = gene_count();
  const auto fitness = [&](const Eigen::VectorXd& g) {
    set_genes(g);
    const double e = normalised_error(xn, yn);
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
  set_genes(population[best]);
  return errors[best];
}

Mlp::TrainResult Mlp::train(const Eigen::MatrixXd& x, const Eigen::VectorXd& y, const TrainOptions& o) {
  o.validate();
  const Eigen::MatrixXd xn = normalised_inputs(x);
  const Eigen::VectorXd yn = normalised_targets(y);
  const double count = static_cast<double>(yn.size());
  TrainResult result;
  double e = normalised_error(xn, yn);
  result.initial_error = e;
  double rate = o.learning_rate;
  for (int epoch = 0; epoch < o.epochs && e > o.goal_error; ++epoch) {
    ++result.epochs;
    // Gradient of E (eqs. 14–17): δ_out = (ŷ − y)/N, δ_hid = (δ_out·w2ᵀ)∘(1 − a²).
    const Eigen::MatrixXd a = ((xn * w1_.transpose()).rowwise() + b1_.transpose()).array().tanh().matrix();
    const Eigen::VectorXd d_out = (((a * w2_).array() + b2_ - yn.array()) / count).matrix();
    const Eigen::MatrixXd d_hid = ((d_out * w2_.transpose()).array() * (1.0 - a.array().square())).matrix();
    const Eigen::VectorXd old = genes();
    w1_ -= rate * d_hid.transpose() * xn;
    b1_ -= rate * d_hid.colwise().sum().transpose();
    w2_ -= rate * a.transpose() * d_out;
    b2_ -= rate * d_out.sum();
    const double e_new = normalised_error(xn, yn);
    if (!std::isfinite(e_new) || e_new > o.max_error_increase * e) {  // eq. 18 as read: undo, halve
      set_genes(old);
      rate *= o.rate_decrease;
      continue;
    }
    if (e_new < e) rate *= o.rate_increase;
    e = e_new;
  }
  result.final_error = e;
  return result;
}

}  // namespace wb
