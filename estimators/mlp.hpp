#pragma once
/// @file
/// A small multilayer perceptron with one hidden layer and one output, trained by back-propagation
/// with an adaptive learning rate, its initial weights chosen by a genetic algorithm: the GA–BP
/// network of [Jia 2023] §4 (a 4–10–1 network for the engine torque).
///
/// @system Mlp
///   input   x ∈ ℝⁿ (any units; normalised inside to [−1, 1] by the training data's ranges,
///           MATLAB's mapminmax, the extraction's default: the seed gives none)
///   output  ŷ (the training target's unit)
///   state   W1 (H×n), b1 (H), w2 (H), b2: the weights and thresholds; the normalisation ranges
///   ŷ = denorm(w2ᵀ·tanh(W1·norm(x) + b1) + b2)   (tansig hidden, purelin output: the extraction's default)
///
/// Training, on the normalised data, error E = mean of (ŷ − y)²/2:
///   BP (eqs. 14–17): full-batch gradient descent, δ_out = ŷ − y, δ_hid = w2·δ_out·(1 − a²);
///   adaptive rate (eq. 18, with the erratum followed: the printed second condition "e(s−1) <
///   1.04·e(s−2)" is always true when the first is, so it is read as MATLAB's traingda rule "e(s−1)
///   > 1.04·e(s−2)"): an epoch whose error rose by more than 4 % is undone and the rate halved; one
///   whose error fell raises the rate by 5 %; otherwise the rate is kept. The initial rate is not
///   in the seed (default 0.01, MATLAB's).
///   GA (§4: 30 generations, a population of 5, crossover 0.7, mutation 0.1): real-coded
///   chromosomes of every weight and threshold (H·n + 2·H + 1 genes, 61 for 4–10–1), genes in
///   [−gene_bound, gene_bound]; fitness the training error E of the network the chromosome makes
///   (minimised); the best kept (elitism); parents by binary tournament; arithmetic crossover
///   (child = α·a + (1 − α)·b, α uniform) with probability 0.7 per pair; each gene mutated with
///   probability 0.1 by a normal step of σ = gene_bound/3, clamped. The seed names none of the
///   operators; these are the extraction's defaults (the common MATLAB GA–BP template).
/// Every random draw comes from one RandomStream seeded by the caller: the same seed gives the
/// same network.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace wb {

/// One-hidden-layer perceptron with GA initialisation and adaptive-rate BP (see file comment).
class Mlp {
 public:
  /// Back-propagation settings.
  struct TrainOptions {
    int epochs = 1000;               ///< most epochs [-] (the seed gives no stopping rule)
    double learning_rate = 0.01;     ///< initial rate χ(0) [-] (not in the seed; MATLAB's default)
    double rate_increase = 1.05;     ///< χ ×= this after an epoch that lowered E ([Jia 2023] eq. 18)
    double rate_decrease = 0.5;      ///< χ ×= this after an epoch undone ([Jia 2023] eq. 18)
    double max_error_increase = 1.04;  ///< an epoch raising E by more than this factor is undone (eq. 18)
    double goal_error = 0.0;         ///< stop once E ≤ this [-] (normalised units)
    /// Throws InputError naming the first invalid setting.
    void validate() const;
  };
  /// Genetic-algorithm settings.
  struct GaOptions {
    int generations = 30;           ///< [Jia 2023] §4
    int population = 5;             ///< [Jia 2023] §4
    double crossover = 0.7;         ///< probability per pair [Jia 2023] §4
    double mutation = 0.1;          ///< probability per gene [Jia 2023] §4
    double gene_bound = 3.0;        ///< genes in [−bound, bound] (the extraction's default)
    /// Throws InputError naming the first invalid setting.
    void validate() const;
  };
  /// What a training did.
  struct TrainResult {
    double initial_error = 0.0;  ///< E of the starting weights [-]
    double final_error = 0.0;    ///< E at the end [-]
    int epochs = 0;              ///< epochs run
  };

  /// A network of `inputs` inputs and `hidden` hidden neurons (both ≥ 1), all weights zero.
  Mlp(int inputs, int hidden);

  /// Number of inputs.
  int inputs() const { return static_cast<int>(w1_.cols()); }
  /// Number of hidden neurons.
  int hidden() const { return static_cast<int>(w1_.rows()); }
  /// Number of weights and thresholds (genes of a chromosome).
  int gene_count() const { return hidden() * inputs() + 2 * hidden() + 1; }
  /// The weights and thresholds as one vector: W1 row by row, b1, w2, b2.
  Eigen::VectorXd genes() const;
  /// Sets every weight and threshold from a vector of gene_count() values.
  void set_genes(const Eigen::VectorXd& genes);

  /// Sets the normalisation from the training data: each input's and the target's range (a
  /// constant column maps to 0). x has one sample per row.
  void fit_normalisation(const Eigen::MatrixXd& x, const Eigen::VectorXd& y);
  /// The prediction for one input vector (physical units).
  double predict(const Eigen::VectorXd& x) const;
  /// Training error E on (x, y) in normalised units.
  double error(const Eigen::MatrixXd& x, const Eigen::VectorXd& y) const;

  /// Chooses the initial weights by the GA, drawing from a stream seeded `seed`; returns E of the
  /// best chromosome. Needs fit_normalisation() first.
  double initialise_by_ga(const Eigen::MatrixXd& x, const Eigen::VectorXd& y, const GaOptions& options,
                          std::uint64_t seed);
  /// Random initial weights, uniform in [−bound, bound] (the plain-BP control of [Jia 2023]).
  void initialise_randomly(double bound, std::uint64_t seed);
  /// Trains by BP with the adaptive rate from the current weights.
  TrainResult train(const Eigen::MatrixXd& x, const Eigen::VectorXd& y, const TrainOptions& options);

 private:
  Eigen::MatrixXd normalised_inputs(const Eigen::MatrixXd& x) const;
  Eigen::VectorXd normalised_targets(const Eigen::VectorXd& y) const;
  double normalised_error(const Eigen::MatrixXd& xn, const Eigen::VectorXd& yn) const;

  Eigen::MatrixXd w1_;
  Eigen::VectorXd b1_;
  Eigen::VectorXd w2_;
  double b2_ = 0.0;
  Eigen::VectorXd x_min_, x_span_;  // per input: min and (max − min), 0 for a constant
  double y_min_ = 0.0, y_span_ = 0.0;
};

}  // namespace wb
