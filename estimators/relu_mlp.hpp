#pragma once
/// @file
/// A multilayer perceptron regressor with one hidden ReLU layer and standardised inputs and output,
/// its trainer, and its weights file. [RTME 2023] §2.4 regresses trip mass on five inputs with one
/// hidden ReLU layer (100 or 1024 units: the paper says both), a linear output, z-score scaling
/// (scikit-learn's StandardScaler) and a logarithmic loss; its optimiser is not given: Adam here.
///
/// @system ReluMlp
///   input    x ∈ ℝⁿ (any units; standardised inside)
///   output   y ∈ ℝ
///   parameters  μ_x, σ_x ∈ ℝⁿ, W1 ∈ ℝ^{h×n}, b1 ∈ ℝʰ, w2 ∈ ℝʰ, b2, μ_y, σ_y
///   y = μ_y + σ_y·(w2ᵀ·max(0, W1·(x − μ_x)/σ_x + b1) + b2)
///
/// Training minimises the mean squared error of the standardised output over minibatches by Adam
/// (β1 0.9, β2 0.999, ε 1e-8), weights drawn He-uniform (W1) and Glorot-uniform (w2) from a
/// std::mt19937_64 seeded with `seed`, the samples reshuffled every epoch (Fisher–Yates on the same
/// generator). Everything is sequential, so the same data and options give bit-identical weights.
///
/// Weights file (text, one record a line, '#' comments and blank lines ignored, in this order):
///   weighbridge_mlp 1
///   inputs NAME1 … NAMEn          the input names, in order
///   target NAME                   what the output is
///   hidden h
///   input_mean μ1 … μn
///   input_std σ1 … σn             each > 0
///   output_mean μ_y
///   output_std σ_y                > 0
///   w1 W1[i][0] … W1[i][n−1]      h lines, row i of W1
///   b1 b1[0] … b1[h−1]
///   w2 w2[0] … w2[h−1]
///   b2 b2
/// Numbers are decimal (written with 17 significant digits, so a file read back predicts the same).

#include <Eigen/Core>
#include <cstdint>
#include <istream>
#include <ostream>
#include <string>
#include <vector>

namespace wb {

/// How an ReluMlp is trained.
struct ReluMlpTraining {
  int hidden = 64;              ///< hidden units (the paper: 100 or 1024)
  int epochs = 200;             ///< passes over the data (the paper: 10)
  int batch_size = 64;          ///< samples per Adam step (the paper: 2000)
  double learning_rate = 1e-3;  ///< Adam step size
  std::uint64_t seed = 1;       ///< seed of the weights and the shuffles
  /// Throws InputError naming the first invalid option.
  void validate() const;
};

/// One-hidden-layer ReLU regressor (see file comment).
class ReluMlp {
 public:
  /// What a weights file names besides the weights.
  struct Names {
    std::vector<std::string> inputs;  ///< input names, in order
    std::string target;               ///< output name
  };

  /// Trains on `x` (one sample a row, n columns) and `y` (one target a sample); InputError for
  /// fewer than two samples, a NaN in the data, or invalid options.
  static ReluMlp train(const Eigen::MatrixXd& x, const Eigen::VectorXd& y, const ReluMlpTraining& training, Names names);
  /// Reads a weights file's text from `in`; `file` names it in messages. Throws InputError with
  /// file, line, key and the shape expected for anything missing, malformed or out of domain.
  static ReluMlp read(std::istream& in, const std::string& file);
  /// Reads the weights file at `path` (InputError if it cannot be opened, or as read()).
  static ReluMlp read_file(const std::string& path);
  /// Writes the weights file's text.
  void write(std::ostream& out) const;

  /// The output for one input vector (n values).
  double predict(const Eigen::Ref<const Eigen::VectorXd>& x) const;
  /// The outputs for one sample a row.
  Eigen::VectorXd predict_rows(const Eigen::MatrixXd& x) const;
  /// Number of inputs n.
  int inputs() const { return static_cast<int>(input_mean_.size()); }
  /// Number of hidden units h.
  int hidden() const { return static_cast<int>(b1_.size()); }
  /// Input and target names.
  const Names& names() const { return names_; }

 private:
  Names names_;
  Eigen::VectorXd input_mean_, input_std_;
  Eigen::MatrixXd w1_;  // h × n
  Eigen::VectorXd b1_, w2_;
  double b2_ = 0.0;
  double output_mean_ = 0.0, output_std_ = 1.0;
};

}  // namespace wb
