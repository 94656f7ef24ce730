#include "estimators/mlp.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <utility>

#include "core/error.hpp"

namespace wb {
namespace {

constexpr const char* kMagic = "weighbridge_mlp";

// Min-max: maps v from [min, min + span] to [−1, 1]; a constant (span 0) to 0.
double to_unit(double v, double min, double span) { return span > 0.0 ? 2.0 * (v - min) / span - 1.0 : 0.0; }

// Standardise: the standard deviation used to scale a column; a constant column (one vehicle model)
// scales by 1.
double scale_of(const Eigen::Ref<const Eigen::VectorXd>& v, double mean) {
  const double var = (v.array() - mean).square().mean();
  const double sd = std::sqrt(var);
  return sd > 1e-12 * std::max(1.0, std::abs(mean)) ? sd : 1.0;
}

// The lines of a weights file, one record at a time.
class RecordReader {
 public:
  RecordReader(std::istream& in, std::string file) : in_(in), file_(std::move(file)) {}

  // The next record, which must be `key`: its values as text. `shape` says what is expected.
  std::vector<std::string> next(const std::string& key, const std::string& shape) {
    std::string line;
    while (std::getline(in_, line)) {
      ++line_;
      if (line.size() > 1000000) fail(key, "line too long; expected " + shape);
      const auto hash = line.find('#');
      if (hash != std::string::npos) line.erase(hash);
      std::istringstream words(line);
      std::string first;
      if (!(words >> first)) continue;
      if (first != key) fail(key, "expected '" + key + "' (" + shape + "), found '" + printable(first) + "'");
      std::vector<std::string> values;
      for (std::string w; words >> w;) values.push_back(w);
      return values;
    }
    ++line_;
    fail(key, "expected '" + key + "' (" + shape + "), found the end of the file");
  }

  // `count` finite numbers (`shape` in the message).
  std::vector<double> numbers(const std::string& key, std::size_t count, const std::string& shape) {
    const std::vector<std::string> words = next(key, shape);
    if (words.size() != count) {
      fail(key, "expected " + shape + ", found " + std::to_string(words.size()) + " value" + (words.size() == 1 ? "" : "s"));
    }
    std::vector<double> out;
    out.reserve(count);
    for (const std::string& w : words) {
      char* end = nullptr;
      errno = 0;
      const double x = std::strtod(w.c_str(), &end);
      if (end == w.c_str() || *end != '\0' || !std::isfinite(x) || errno == ERANGE) {
        fail(key, "'" + printable(w) + "' is not a finite number; expected " + shape);
      }
      out.push_back(x);
    }
    return out;
  }

  // One whole number in [lo, hi].
  int integer(const std::string& key, int lo, int hi) {
    const std::string shape = "one whole number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
    const double x = numbers(key, 1, shape).front();
    if (x != std::floor(x) || x < lo || x > hi) fail(key, "expected " + shape);
    return static_cast<int>(x);
  }

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw InputError(SourceLocation{file_, line_, 0, key}, what);
  }

 private:
  static std::string printable(const std::string& s) {
    std::string out;
    for (const char c : s.substr(0, 40)) out += (c >= 0x20 && c < 0x7f) ? c : '?';
    return out;
  }
  std::istream& in_;
  std::string file_;
  int line_ = 0;
};

Eigen::VectorXd vec(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

void write_row(std::ostream& out, const char* key, const Eigen::Ref<const Eigen::VectorXd>& v) {
  out << key;
  for (Eigen::Index i = 0; i < v.size(); ++i) out << ' ' << v(i);
  out << '\n';
}

}  // namespace

Mlp::Mlp(int inputs, int hidden, Activation activation, Scaling scaling) : activation_(activation), scaling_(scaling) {
  require_input(inputs >= 1 && hidden >= 1, "mlp: needs at least one input and one hidden neuron");
  w1_ = Eigen::MatrixXd::Zero(hidden, inputs);
  b1_ = Eigen::VectorXd::Zero(hidden);
  w2_ = Eigen::VectorXd::Zero(hidden);
  // the identity of each scaling's parameters; min-max before fitting maps everything to 0
  x_offset_ = Eigen::VectorXd::Zero(inputs);
  x_scale_ = scaling == Scaling::kMinMax ? Eigen::VectorXd::Zero(inputs) : Eigen::VectorXd::Ones(inputs);
  y_scale_ = scaling == Scaling::kMinMax ? 0.0 : 1.0;
}

void Mlp::set_names(Names names) {
  require_input(names.inputs.size() == static_cast<std::size_t>(inputs()), "mlp training: one name per input");
  names_ = std::move(names);
}

Eigen::VectorXd Mlp::as_genes(const Eigen::MatrixXd& w1, const Eigen::VectorXd& b1, const Eigen::VectorXd& w2, double b2) const {
  WB_CHECK(w1.rows() == hidden() && w1.cols() == inputs() && b1.size() == hidden() && w2.size() == hidden(),
           "mlp: weights of the wrong shape");
  Eigen::VectorXd v(gene_count());
  int k = 0;
  for (int j = 0; j < hidden(); ++j)
    for (int i = 0; i < inputs(); ++i) v(k++) = w1(j, i);
  for (int j = 0; j < hidden(); ++j) v(k++) = b1(j);
  for (int j = 0; j < hidden(); ++j) v(k++) = w2(j);
  v(k) = b2;
  return v;
}

Eigen::VectorXd Mlp::genes() const { return as_genes(w1_, b1_, w2_, b2_); }

Eigen::VectorXd Mlp::genes_of(const Gradient& g) const { return as_genes(g.w1, g.b1, g.w2, g.b2); }

void Mlp::set_genes(const Eigen::VectorXd& g) {
  WB_CHECK(g.size() == gene_count(), "mlp: a chromosome of the wrong length");
  int k = 0;
  for (int j = 0; j < hidden(); ++j)
    for (int i = 0; i < inputs(); ++i) w1_(j, i) = g(k++);
  for (int j = 0; j < hidden(); ++j) b1_(j) = g(k++);
  for (int j = 0; j < hidden(); ++j) w2_(j) = g(k++);
  b2_ = g(k);
}

void Mlp::set_weights(const Eigen::MatrixXd& w1, const Eigen::VectorXd& b1, const Eigen::VectorXd& w2, double b2) {
  WB_CHECK(w1.rows() == hidden() && w1.cols() == inputs() && b1.size() == hidden() && w2.size() == hidden(),
           "mlp: weights of the wrong shape");
  w1_ = w1;
  b1_ = b1;
  w2_ = w2;
  b2_ = b2;
}

void Mlp::fit_scaling(const Eigen::MatrixXd& x, const Eigen::VectorXd& y) {
  WB_CHECK(x.cols() == inputs() && x.rows() == y.size() && y.size() > 0, "mlp: training data of the wrong shape");
  if (scaling_ == Scaling::kMinMax) {
    x_offset_ = x.colwise().minCoeff().transpose();
    x_scale_ = x.colwise().maxCoeff().transpose() - x_offset_;
    y_offset_ = y.minCoeff();
    y_scale_ = y.maxCoeff() - y_offset_;
    return;
  }
  x_offset_ = x.colwise().mean().transpose();
  x_scale_.resize(x.cols());
  for (Eigen::Index j = 0; j < x.cols(); ++j) x_scale_(j) = scale_of(x.col(j), x_offset_(j));
  y_offset_ = y.mean();
  y_scale_ = scale_of(y, y_offset_);
}

Mlp::Samples Mlp::scaled_inputs(const Eigen::MatrixXd& x) const {
  WB_CHECK(x.cols() == inputs(), "mlp: inputs of the wrong width");
  Samples z(x.cols(), x.rows());
  for (Eigen::Index r = 0; r < x.rows(); ++r) {
    for (Eigen::Index c = 0; c < x.cols(); ++c) {
      z(c, r) = scaling_ == Scaling::kMinMax ? to_unit(x(r, c), x_offset_(c), x_scale_(c)) : (x(r, c) - x_offset_(c)) / x_scale_(c);
    }
  }
  return z;
}

Eigen::RowVectorXd Mlp::scaled_targets(const Eigen::VectorXd& y) const {
  Eigen::RowVectorXd t(y.size());
  for (Eigen::Index r = 0; r < y.size(); ++r) {
    t(r) = scaling_ == Scaling::kMinMax ? to_unit(y(r), y_offset_, y_scale_) : (y(r) - y_offset_) / y_scale_;
  }
  return t;
}

double Mlp::predict(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  WB_CHECK(x.size() == inputs(), "mlp: an input of the wrong length");
  Eigen::VectorXd z(x.size());
  for (Eigen::Index c = 0; c < x.size(); ++c) {
    z(c) = scaling_ == Scaling::kMinMax ? to_unit(x(c), x_offset_(c), x_scale_(c)) : (x(c) - x_offset_(c)) / x_scale_(c);
  }
  const Eigen::VectorXd a =
      activation_ == Activation::kTanh ? (w1_ * z + b1_).array().tanh().matrix().eval() : (w1_ * z + b1_).cwiseMax(0.0).eval();
  const double u = w2_.dot(a) + b2_;
  return scaling_ == Scaling::kMinMax ? y_offset_ + 0.5 * (u + 1.0) * y_scale_ : y_offset_ + y_scale_ * u;
}

Eigen::VectorXd Mlp::predict_rows(const Eigen::MatrixXd& x) const {
  Eigen::VectorXd y(x.rows());
  for (Eigen::Index i = 0; i < x.rows(); ++i) y(i) = predict(x.row(i).transpose());
  return y;
}

void Mlp::check_batch(Eigen::Index z_rows, Eigen::Index z_cols, Eigen::Index h_rows, Eigen::Index h_cols,
                      Eigen::Index outs) const {
  WB_CHECK(z_rows == inputs() && h_rows == hidden() && h_cols == z_cols && outs == z_cols, "mlp: a batch of the wrong shape");
}

double Mlp::scaled_error(const Samples& z, const Eigen::RowVectorXd& t) const {
  Samples a(hidden(), z.cols());
  Eigen::RowVectorXd out(z.cols());
  forward(z, a, out);
  return 0.5 * (out - t).squaredNorm() / static_cast<double>(t.size());
}

double Mlp::error(const Eigen::MatrixXd& x, const Eigen::VectorXd& y) const {
  return scaled_error(scaled_inputs(x), scaled_targets(y));
}

void Mlp::write(std::ostream& out) const {
  WB_CHECK(activation_ == Activation::kRelu && scaling_ == Scaling::kStandardise,
           "mlp: the weights file holds a ReLU network with standardised scaling only");
  out << std::setprecision(17);
  out << "# a one-hidden-layer ReLU perceptron (estimators/mlp.hpp describes the format)\n";
  out << kMagic << " 1\ninputs";
  for (const std::string& s : names_.inputs) out << ' ' << s;
  out << "\ntarget " << names_.target << "\nhidden " << hidden() << '\n';
  write_row(out, "input_mean", x_offset_);
  write_row(out, "input_std", x_scale_);
  out << "output_mean " << y_offset_ << "\noutput_std " << y_scale_ << '\n';
  for (Eigen::Index i = 0; i < w1_.rows(); ++i) write_row(out, "w1", w1_.row(i).transpose());
  write_row(out, "b1", b1_);
  write_row(out, "w2", w2_);
  out << "b2 " << b2_ << '\n';
}

Mlp Mlp::read(std::istream& in, const std::string& file) {
  RecordReader r(in, file);
  if (r.integer(kMagic, 1, 1) != 1) r.fail(kMagic, "unknown version");
  Names names;
  names.inputs = r.next("inputs", "the input names, one or more");
  const auto n = names.inputs.size();
  if (n < 1 || n > static_cast<std::size_t>(kMaxInputs)) r.fail("inputs", "expected 1 to 1000 input names");
  const std::vector<std::string> target = r.next("target", "one name");
  if (target.size() != 1) r.fail("target", "expected one name, found " + std::to_string(target.size()));
  names.target = target.front();
  const int h = r.integer("hidden", 1, kMaxHidden);
  const std::string per_input = std::to_string(n) + " numbers (one per input)";
  const std::string per_unit = std::to_string(h) + " numbers (one per hidden unit)";
  const Eigen::VectorXd input_mean = vec(r.numbers("input_mean", n, per_input));
  const Eigen::VectorXd input_std = vec(r.numbers("input_std", n, per_input));
  if (!(input_std.array() > 0.0).all()) r.fail("input_std", "expected " + per_input + ", each > 0");
  const double output_mean = r.numbers("output_mean", 1, "one number").front();
  const double output_std = r.numbers("output_std", 1, "one number > 0").front();
  if (!(output_std > 0.0)) r.fail("output_std", "expected one number > 0");
  // W1 grows row by row as the file gives them: a file claiming a huge layer runs out of rows
  // before it can make us allocate for it
  std::vector<double> w1;
  for (int i = 0; i < h; ++i) {
    const std::vector<double> row = r.numbers("w1", n, per_input + ", row " + std::to_string(i + 1) + " of " + std::to_string(h));
    w1.insert(w1.end(), row.begin(), row.end());
  }
  const Eigen::MatrixXd w1m = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
      w1.data(), h, static_cast<Eigen::Index>(n));
  const Eigen::VectorXd b1 = vec(r.numbers("b1", static_cast<std::size_t>(h), per_unit));
  const Eigen::VectorXd w2 = vec(r.numbers("w2", static_cast<std::size_t>(h), per_unit));
  const double b2 = r.numbers("b2", 1, "one number").front();
  std::string rest;
  while (std::getline(in, rest)) {
    const auto hash = rest.find('#');
    if (hash != std::string::npos) rest.erase(hash);
    if (rest.find_first_not_of(" \t\r") != std::string::npos) r.fail("b2", "expected the end of the file after 'b2'");
  }
  Mlp m(static_cast<int>(n), h, Activation::kRelu, Scaling::kStandardise);
  m.names_ = std::move(names);
  m.x_offset_ = input_mean;
  m.x_scale_ = input_std;
  m.y_offset_ = output_mean;
  m.y_scale_ = output_std;
  m.set_weights(w1m, b1, w2, b2);
  return m;
}

Mlp Mlp::read_file(const std::string& path) {
  std::ifstream in(path);
  require_input(in.good(), "cannot open the weights file '" + path + "'");
  return read(in, path);
}

}  // namespace wb
