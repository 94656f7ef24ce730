#pragma once
/// @file
/// The project's one small multilayer perceptron: one hidden layer, one linear output, its input and
/// target scaling and its hidden activation each a choice, its weights as one vector (for the GA),
/// its forward pass and its gradient by back-propagation, and its text weights file. The trainers
/// that sit on top of it are in estimators/mlp_trainers.hpp: GA initialisation and adaptive-rate
/// back-propagation ([Jia 2023] §4, gabp_torque's 4–10–1 torque network: tanh, min-max) and Adam
/// ([RTME 2023] §2.4, the mlp estimator's mass regressor: ReLU, standardised).
///
/// @system Mlp
///   input    x ∈ ℝⁿ (any units; scaled inside)
///   output   ŷ ∈ ℝ (the training target's unit)
///   parameters  W1 ∈ ℝ^{h×n}, b1 ∈ ℝʰ, w2 ∈ ℝʰ, b2; the scaling of each input and of the target
///   ŷ = unscale(w2ᵀ·σ(W1·scale(x) + b1) + b2)
/// Activation σ: tanh (MATLAB's tansig, [Jia 2023]: the extraction's default) or ReLU max(0, ·)
/// ([RTME 2023] §2.4).
/// Scaling, fitted to the training data (fit_scaling()):
///   min-max   to [−1, 1] by each column's range (MATLAB's mapminmax; a constant column maps to 0):
///             scale(v) = 2·(v − min)/span − 1, unscale(u) = min + (u + 1)·span/2;
///   standardise  z-scores (scikit-learn's StandardScaler; a constant column is scaled by 1):
///             scale(v) = (v − μ)/σ, unscale(u) = μ + σ·u.
/// Back-propagation (backprop()), for a batch of scaled samples and dL/dŷ per sample:
///   ∂L/∂w2 = A·δ_out, ∂L/∂b2 = Σ δ_out, δ_hid = (w2·δ_outᵀ)∘σ'(A), ∂L/∂W1 = δ_hid·Zᵀ, ∂L/∂b1 = Σ δ_hid
///   with A = σ(W1·Z + b1) and σ'(a) = 1 − a² (tanh) or [a > 0] (ReLU) ([Jia 2023] eqs. 14–17).
///
/// Weights file (text, one record a line, '#' comments and blank lines ignored, in this order; only
/// for a ReLU network with standardised scaling, the mlp estimator's):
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
#include <istream>
#include <ostream>
#include <string>
#include <vector>

#include "core/error.hpp"

namespace wb {

/// One-hidden-layer perceptron with a choice of activation and scaling (see file comment).
class Mlp {
 public:
  /// The hidden layer's activation.
  enum class Activation { kTanh, kRelu };
  /// How inputs and target are scaled.
  enum class Scaling { kMinMax, kStandardise };
  /// What a weights file names besides the weights.
  struct Names {
    std::vector<std::string> inputs;  ///< input names, in order
    std::string target;               ///< output name
  };
  /// Most inputs a weights file or a trainer takes.
  static constexpr int kMaxInputs = 1000;
  /// Most hidden neurons a weights file or a trainer takes.
  static constexpr int kMaxHidden = 100000;
  /// Scaled samples, one a column (n × samples), stored row by row: the memory of one sample a row.
  using Samples = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  /// ∂L/∂(every weight), laid out as the weights.
  struct Gradient {
    Eigen::MatrixXd w1;  ///< h × n
    Eigen::VectorXd b1;  ///< h
    Eigen::VectorXd w2;  ///< h
    double b2 = 0.0;     ///< the output's threshold
  };

  /// A network of `inputs` inputs and `hidden` hidden neurons (both ≥ 1, else InputError), all
  /// weights zero, the scaling the identity until fit_scaling().
  Mlp(int inputs, int hidden, Activation activation, Scaling scaling);

  /// Number of inputs n.
  int inputs() const { return static_cast<int>(w1_.cols()); }
  /// Number of hidden neurons h.
  int hidden() const { return static_cast<int>(w1_.rows()); }
  /// The hidden activation.
  Activation activation() const { return activation_; }
  /// The scaling of inputs and target.
  Scaling scaling() const { return scaling_; }
  /// Input and target names (empty unless set or read from a file).
  const Names& names() const { return names_; }
  /// Sets the input and target names (InputError unless one name per input).
  void set_names(Names names);

  /// Number of weights and thresholds (genes of a chromosome): h·n + 2·h + 1.
  int gene_count() const { return hidden() * inputs() + 2 * hidden() + 1; }
  /// The weights and thresholds as one vector: W1 row by row, b1, w2, b2.
  Eigen::VectorXd genes() const;
  /// Sets every weight and threshold from a vector of gene_count() values.
  void set_genes(const Eigen::VectorXd& genes);
  /// A gradient as one vector, in the order of genes().
  Eigen::VectorXd genes_of(const Gradient& g) const;
  /// Sets W1, b1, w2 and b2: a trainer's initial weights.
  void set_weights(const Eigen::MatrixXd& w1, const Eigen::VectorXd& b1, const Eigen::VectorXd& w2, double b2);

  /// Fits the scaling to the training data (one sample a row, a target each; see file comment).
  void fit_scaling(const Eigen::MatrixXd& x, const Eigen::VectorXd& y);
  /// The scaled inputs, one sample a column (n × samples).
  Samples scaled_inputs(const Eigen::MatrixXd& x) const;
  /// The scaled targets, as a row (1 × samples).
  Eigen::RowVectorXd scaled_targets(const Eigen::VectorXd& y) const;

  /// The prediction for one input vector (physical units).
  double predict(const Eigen::Ref<const Eigen::VectorXd>& x) const;
  /// The predictions for one sample a row.
  Eigen::VectorXd predict_rows(const Eigen::MatrixXd& x) const;
  /// Forward pass of scaled samples `z` (n × b): the hidden activations into `hidden` (h × b) and
  /// the scaled outputs into `out` (1 × b); both sized by the caller. Templates so that a trainer
  /// keeps its own storage order (column-major minibatches for Adam, Samples for the full-batch
  /// BP): Eigen's products sum in the order of the storage, and each trainer's weights stay bit for bit.
  template <class Z, class H, class O>
  void forward(const Eigen::MatrixBase<Z>& z, const Eigen::MatrixBase<H>& hidden, const Eigen::MatrixBase<O>& out) const;
  /// Gradient by back-propagation of scaled samples `z` (n × b) whose hidden activations forward()
  /// gave as `hidden`, for the loss's derivative by each scaled output `d_out` (1 × b).
  template <class Z, class H, class D>
  Gradient backprop(const Eigen::MatrixBase<Z>& z, const Eigen::MatrixBase<H>& hidden, const Eigen::MatrixBase<D>& d_out) const;
  /// One gradient-descent step (rate > 0), θ −= rate·∂L/∂θ, back-propagated as backprop() does, each
  /// product scaled by the rate before it is subtracted (the roundings full-batch BP has always had).
  template <class Z, class H, class D>
  void descend(const Eigen::MatrixBase<Z>& z, const Eigen::MatrixBase<H>& hidden, const Eigen::MatrixBase<D>& d_out, double rate);
  /// E = mean of (ŷ − y)²/2 over scaled samples (z one a column, t a row).
  double scaled_error(const Samples& z, const Eigen::RowVectorXd& t) const;
  /// E on (x one sample a row, y) in scaled units.
  double error(const Eigen::MatrixXd& x, const Eigen::VectorXd& y) const;

  /// Reads a weights file's text from `in` (a ReLU, standardised network); `file` names it in
  /// messages. Throws InputError with file, line, key and the shape expected for anything missing,
  /// malformed or out of domain.
  static Mlp read(std::istream& in, const std::string& file);
  /// Reads the weights file at `path` (InputError if it cannot be opened, or as read()).
  static Mlp read_file(const std::string& path);
  /// Writes the weights file's text (a ReLU, standardised network only: a programmer error otherwise).
  void write(std::ostream& out) const;

 private:
  Eigen::VectorXd as_genes(const Eigen::MatrixXd& w1, const Eigen::VectorXd& b1, const Eigen::VectorXd& w2, double b2) const;
  void check_batch(Eigen::Index z_rows, Eigen::Index z_cols, Eigen::Index h_rows, Eigen::Index h_cols, Eigen::Index outs) const;
  // Back-propagation: `rate` 0 sets (w1, b1, w2, b2) to ∂L/∂θ; otherwise subtracts rate·∂L/∂θ from
  // them, each product scaled and evaluated before it is subtracted (they may be the network's own
  // weights: δ_hid is computed from w2 before anything changes).
  template <class Z, class H, class D>
  void apply_gradient(const Eigen::MatrixBase<Z>& z, const Eigen::MatrixBase<H>& hidden, const Eigen::MatrixBase<D>& d_out,
                      double rate, Eigen::MatrixXd& w1, Eigen::VectorXd& b1, Eigen::VectorXd& w2, double& b2) const;

  Activation activation_;
  Scaling scaling_;
  Names names_;
  Eigen::MatrixXd w1_;  // h × n
  Eigen::VectorXd b1_, w2_;
  double b2_ = 0.0;
  // per input and for the target: min-max: the minimum and the span (max − min, 0 for a constant);
  // standardise: the mean and the standard deviation
  Eigen::VectorXd x_offset_, x_scale_;
  double y_offset_ = 0.0, y_scale_ = 1.0;
};

template <class Z, class H, class O>
void Mlp::forward(const Eigen::MatrixBase<Z>& z, const Eigen::MatrixBase<H>& hidden_out, const Eigen::MatrixBase<O>& out_out) const {
  auto& hidden = hidden_out.const_cast_derived();
  auto& out = out_out.const_cast_derived();
  check_batch(z.rows(), z.cols(), hidden.rows(), hidden.cols(), out.size());
  hidden.noalias() = w1_ * z;
  hidden.colwise() += b1_;
  if (activation_ == Activation::kTanh) {
    hidden = hidden.array().tanh().matrix();
  } else {
    hidden = hidden.cwiseMax(0.0);
  }
  out.noalias() = w2_.transpose() * hidden;
  out.array() += b2_;
}

template <class Z, class H, class D>
void Mlp::apply_gradient(const Eigen::MatrixBase<Z>& z, const Eigen::MatrixBase<H>& hidden, const Eigen::MatrixBase<D>& d_out,
                         double rate, Eigen::MatrixXd& w1, Eigen::VectorXd& b1, Eigen::VectorXd& w2, double& b2) const {
  check_batch(z.rows(), z.cols(), hidden.rows(), hidden.cols(), d_out.size());
  typename H::PlainObject d_hid(hidden.rows(), hidden.cols());  // δ_hid, stored as the activations
  d_hid.noalias() = w2_ * d_out;
  if (activation_ == Activation::kTanh) {
    d_hid = (d_hid.array() * (1.0 - hidden.array().square())).matrix();
  } else {
    d_hid = (hidden.array() > 0.0).select(d_hid, 0.0);
  }
  if (rate == 0.0) {
    w1 = d_hid * z.transpose();
    b1 = d_hid.rowwise().sum();
    w2 = hidden * d_out.transpose();
    b2 = d_out.sum();
    return;
  }
  w1 -= rate * d_hid * z.transpose();
  b1 -= rate * d_hid.rowwise().sum();
  w2 -= rate * hidden * d_out.transpose();
  b2 -= rate * d_out.sum();
}

template <class Z, class H, class D>
Mlp::Gradient Mlp::backprop(const Eigen::MatrixBase<Z>& z, const Eigen::MatrixBase<H>& hidden, const Eigen::MatrixBase<D>& d_out) const {
  Gradient g;
  apply_gradient(z, hidden, d_out, /* rate = */ 0.0, g.w1, g.b1, g.w2, g.b2);
  return g;
}

template <class Z, class H, class D>
void Mlp::descend(const Eigen::MatrixBase<Z>& z, const Eigen::MatrixBase<H>& hidden, const Eigen::MatrixBase<D>& d_out, double rate) {
  WB_CHECK(rate > 0.0, "mlp: a descent step needs a rate > 0");
  apply_gradient(z, hidden, d_out, rate, w1_, b1_, w2_, b2_);
}

}  // namespace wb
