#pragma once
/// @file
/// The trainers of the one network class (estimators/mlp.hpp), each a function on an Mlp: its
/// forward pass, its back-propagated gradient and its weights as one vector.
///
/// **GA–BP** ([Jia 2023] §4; gabp_torque's 4–10–1 tanh, min-max network), error E = mean of
/// (ŷ − y)²/2 in scaled units:
///   BP (eqs. 14–17): full-batch gradient descent, δ_out = (ŷ − y)/N, back-propagated by the network;
///   adaptive rate (eq. 18, with the erratum followed: the printed second condition "e(s−1) <
///   1.04·e(s−2)" is always true when the first is, so it is read as MATLAB's traingda rule "e(s−1)
///   > 1.04·e(s−2)"): an epoch whose error rose by more than 4 % is undone and the rate halved; one
///   whose error fell raises the rate by 5 %; otherwise the rate is kept. The initial rate is not
///   in the seed (default 0.01, MATLAB's).
///   GA (§4: 30 generations, a population of 5, crossover 0.7, mutation 0.1): real-coded
///   chromosomes of every weight and threshold (Mlp::genes(): H·n + 2·H + 1 genes, 61 for 4–10–1),
///   genes in [−gene_bound, gene_bound]; fitness the training error E of the network the chromosome
///   makes (minimised); the best kept (elitism); parents by binary tournament; arithmetic crossover
///   (child = α·a + (1 − α)·b, α uniform) with probability 0.7 per pair; each gene mutated with
///   probability 0.1 by a normal step of σ = gene_bound/3, clamped. The seed names none of the
///   operators; these are the extraction's defaults (the common MATLAB GA–BP template).
///   Every random draw comes from one RandomStream seeded by the caller: the same seed gives the
///   same network.
///
/// **Adam** ([RTME 2023] §2.4, whose optimiser is not given; the mlp estimator's ReLU, standardised
/// network): minimises the mean squared error of the standardised output over minibatches (β1 0.9,
/// β2 0.999, ε 1e-8), weights drawn He-uniform (W1) and Glorot-uniform (w2) from a std::mt19937_64
/// seeded with `seed`, the samples reshuffled every epoch (Fisher–Yates on the same generator).
/// Everything is sequential, so the same data and options give bit-identical weights.

#include <cstdint>

#include <Eigen/Core>

#include "estimators/mlp.hpp"

namespace wb {

/// Back-propagation settings (GA–BP).
struct MlpBackpropOptions {
  int epochs = 1000;               ///< most epochs [-] (the seed gives no stopping rule)
  double learning_rate = 0.01;     ///< initial rate χ(0) [-] (not in the seed; MATLAB's default)
  double rate_increase = 1.05;     ///< χ ×= this after an epoch that lowered E ([Jia 2023] eq. 18)
  double rate_decrease = 0.5;      ///< χ ×= this after an epoch undone ([Jia 2023] eq. 18)
  double max_error_increase = 1.04;  ///< an epoch raising E by more than this factor is undone (eq. 18)
  double goal_error = 0.0;         ///< stop once E ≤ this [-] (scaled units)
  /// Throws InputError naming the first invalid setting.
  void validate() const;
};

/// Genetic-algorithm settings (GA–BP).
struct MlpGaOptions {
  int generations = 30;           ///< [Jia 2023] §4
  int population = 5;             ///< [Jia 2023] §4
  double crossover = 0.7;         ///< probability per pair [Jia 2023] §4
  double mutation = 0.1;          ///< probability per gene [Jia 2023] §4
  double gene_bound = 3.0;        ///< genes in [−bound, bound] (the extraction's default)
  /// Throws InputError naming the first invalid setting.
  void validate() const;
};

/// What a back-propagation did.
struct MlpBackpropResult {
  double initial_error = 0.0;  ///< E of the starting weights [-]
  double final_error = 0.0;    ///< E at the end [-]
  int epochs = 0;              ///< epochs run
};

/// Adam settings, and the network it trains.
struct MlpAdamOptions {
  int hidden = 64;              ///< hidden units (the paper: 100 or 1024)
  int epochs = 200;             ///< passes over the data (the paper: 10)
  int batch_size = 64;          ///< samples per Adam step (the paper: 2000)
  double learning_rate = 1e-3;  ///< Adam step size
  std::uint64_t seed = 1;       ///< seed of the weights and the shuffles
  /// Throws InputError naming the first invalid option.
  void validate() const;
};

/// Chooses `net`'s initial weights by the GA on (x one sample a row, y), drawing from a stream
/// seeded `seed`; returns E of the best chromosome. Needs net.fit_scaling() first.
double initialise_mlp_by_ga(Mlp& net, const Eigen::MatrixXd& x, const Eigen::VectorXd& y, const MlpGaOptions& options,
                            std::uint64_t seed);
/// Random initial weights, uniform in [−bound, bound] (the plain-BP control of [Jia 2023]).
void initialise_mlp_randomly(Mlp& net, double bound, std::uint64_t seed);
/// Trains `net` by full-batch BP with the adaptive rate from its current weights.
MlpBackpropResult train_mlp_by_backprop(Mlp& net, const Eigen::MatrixXd& x, const Eigen::VectorXd& y,
                                        const MlpBackpropOptions& options);

/// A ReLU network with standardised scaling, trained by Adam on `x` (one sample a row, n columns)
/// and `y` (one target a sample), named `names`; InputError for fewer than two samples, a NaN in
/// the data, a name count other than n, or invalid options.
Mlp train_mlp_by_adam(const Eigen::MatrixXd& x, const Eigen::VectorXd& y, const MlpAdamOptions& options, Mlp::Names names);

}  // namespace wb
