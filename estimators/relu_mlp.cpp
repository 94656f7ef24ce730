#include "estimators/relu_mlp.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <limits>
#include <random>
#include <sstream>
#include <utility>

#include "core/error.hpp"

namespace wb {
namespace {

constexpr const char* kMagic = "weighbridge_mlp";
constexpr int kMaxHidden = 100000;
constexpr int kMaxInputs = 1000;

// A uniform double in [0, 1) from the generator's 53 high bits: the same on every standard library
// (std::uniform_real_distribution is not).
double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

// The standard deviation used to scale a column: a constant column (one vehicle model) scales by 1.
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

void ReluMlpTraining::validate() const {
  require_input(hidden >= 1 && hidden <= kMaxHidden, "mlp training: hidden = " + std::to_string(hidden) + " is outside [1, 100000]");
  require_input(epochs >= 1, "mlp training: epochs = " + std::to_string(epochs) + " must be >= 1");
  require_input(batch_size >= 1, "mlp training: batch_size = " + std::to_string(batch_size) + " must be >= 1");
  require_input(std::isfinite(learning_rate) && learning_rate > 0.0,
                "mlp training: learning_rate = " + std::to_string(learning_rate) + " must be > 0");
}

ReluMlp ReluMlp::train(const Eigen::MatrixXd& x, const Eigen::VectorXd& y, const ReluMlpTraining& t, Names names) {
  t.validate();
  const Eigen::Index n = x.rows(), d = x.cols(), h = t.hidden;
  require_input(n >= 2 && y.size() == n, "mlp training: needs at least two samples, one target each");
  require_input(d >= 1 && d <= kMaxInputs, "mlp training: needs 1 to 1000 inputs");
  require_input(x.allFinite() && y.allFinite(), "mlp training: the data holds a NaN or an infinity");
  require_input(names.inputs.size() == static_cast<std::size_t>(d), "mlp training: one name per input");

  ReluMlp m;
  m.names_ = std::move(names);
  m.input_mean_ = x.colwise().mean().transpose();
  m.input_std_.resize(d);
  for (Eigen::Index j = 0; j < d; ++j) m.input_std_(j) = scale_of(x.col(j), m.input_mean_(j));
  m.output_mean_ = y.mean();
  m.output_std_ = scale_of(y, m.output_mean_);
  // standardised data, one sample a column
  const Eigen::MatrixXd z = ((x.rowwise() - m.input_mean_.transpose()).array().rowwise() / m.input_std_.transpose().array())
                                .matrix()
                                .transpose();
  const Eigen::VectorXd target = (y.array() - m.output_mean_) / m.output_std_;

  std::mt19937_64 rng(t.seed);
  const double a1 = std::sqrt(6.0 / static_cast<double>(d));      // He uniform for ReLU
  const double a2 = std::sqrt(6.0 / static_cast<double>(h + 1));  // Glorot uniform, linear output
  m.w1_.resize(h, d);
  for (Eigen::Index i = 0; i < h; ++i) {
    for (Eigen::Index j = 0; j < d; ++j) m.w1_(i, j) = a1 * (2.0 * uniform01(rng) - 1.0);
  }
  m.b1_ = Eigen::VectorXd::Zero(h);
  m.w2_.resize(h);
  for (Eigen::Index i = 0; i < h; ++i) m.w2_(i) = a2 * (2.0 * uniform01(rng) - 1.0);
  m.b2_ = 0.0;

  // Adam moments
  Eigen::MatrixXd mw1 = Eigen::MatrixXd::Zero(h, d), vw1 = mw1;
  Eigen::VectorXd mb1 = Eigen::VectorXd::Zero(h), vb1 = mb1, mw2 = mb1, vw2 = mb1;
  double mb2 = 0.0, vb2 = 0.0;
  constexpr double kBeta1 = 0.9, kBeta2 = 0.999, kEps = 1e-8;
  double beta1_t = 1.0, beta2_t = 1.0;

  std::vector<Eigen::Index> order(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) order[static_cast<std::size_t>(i)] = i;
  const Eigen::Index batch = std::min<Eigen::Index>(t.batch_size, n);
  Eigen::MatrixXd zb(d, batch), hid(h, batch), dh(h, batch);
  Eigen::VectorXd tb(batch);
  Eigen::RowVectorXd out(batch), dout(batch);

  for (int epoch = 0; epoch < t.epochs; ++epoch) {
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
      hk.noalias() = m.w1_ * zk;
      hk.colwise() += m.b1_;
      hk = hk.cwiseMax(0.0);
      auto ok = out.head(b);
      ok.noalias() = m.w2_.transpose() * hk;
      ok.array() += m.b2_;
      // d(mean squared error)/d(output)
      auto dk = dout.head(b);
      dk = (2.0 / static_cast<double>(b)) * (ok - tb.head(b).transpose());
      const Eigen::VectorXd gw2 = hk * dk.transpose();
      const double gb2 = dk.sum();
      auto dhk = dh.leftCols(b);
      dhk.noalias() = m.w2_ * dk;
      dhk = (hk.array() > 0.0).select(dhk, 0.0);
      const Eigen::MatrixXd gw1 = dhk * zk.transpose();
      const Eigen::VectorXd gb1 = dhk.rowwise().sum();

      beta1_t *= kBeta1;
      beta2_t *= kBeta2;
      const double step = t.learning_rate * std::sqrt(1.0 - beta2_t) / (1.0 - beta1_t);
      const auto adam = [&](auto& param, auto& mom, auto& vel, const auto& grad) {
        mom = kBeta1 * mom + (1.0 - kBeta1) * grad;
        vel = kBeta2 * vel + (1.0 - kBeta2) * grad.cwiseProduct(grad);
        param.array() -= step * mom.array() / (vel.array().sqrt() + kEps);
      };
      adam(m.w1_, mw1, vw1, gw1);
      adam(m.b1_, mb1, vb1, gb1);
      adam(m.w2_, mw2, vw2, gw2);
      mb2 = kBeta1 * mb2 + (1.0 - kBeta1) * gb2;
      vb2 = kBeta2 * vb2 + (1.0 - kBeta2) * gb2 * gb2;
      m.b2_ -= step * mb2 / (std::sqrt(vb2) + kEps);
    }
  }
  return m;
}

double ReluMlp::predict(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  const Eigen::VectorXd z = (x - input_mean_).cwiseQuotient(input_std_);
  const Eigen::VectorXd hid = (w1_ * z + b1_).cwiseMax(0.0);
  return output_mean_ + output_std_ * (w2_.dot(hid) + b2_);
}

Eigen::VectorXd ReluMlp::predict_rows(const Eigen::MatrixXd& x) const {
  Eigen::VectorXd y(x.rows());
  for (Eigen::Index i = 0; i < x.rows(); ++i) y(i) = predict(x.row(i).transpose());
  return y;
}

void ReluMlp::write(std::ostream& out) const {
  out << std::setprecision(17);
  out << "# a one-hidden-layer ReLU regressor (estimators/relu_mlp.hpp describes the format)\n";
  out << kMagic << " 1\ninputs";
  for (const std::string& s : names_.inputs) out << ' ' << s;
  out << "\ntarget " << names_.target << "\nhidden " << hidden() << '\n';
  write_row(out, "input_mean", input_mean_);
  write_row(out, "input_std", input_std_);
  out << "output_mean " << output_mean_ << "\noutput_std " << output_std_ << '\n';
  for (Eigen::Index i = 0; i < w1_.rows(); ++i) write_row(out, "w1", w1_.row(i).transpose());
  write_row(out, "b1", b1_);
  write_row(out, "w2", w2_);
  out << "b2 " << b2_ << '\n';
}

ReluMlp ReluMlp::read(std::istream& in, const std::string& file) {
  RecordReader r(in, file);
  if (r.integer(kMagic, 1, 1) != 1) r.fail(kMagic, "unknown version");
  ReluMlp m;
  m.names_.inputs = r.next("inputs", "the input names, one or more");
  const auto n = m.names_.inputs.size();
  if (n < 1 || n > static_cast<std::size_t>(kMaxInputs)) r.fail("inputs", "expected 1 to 1000 input names");
  const std::vector<std::string> target = r.next("target", "one name");
  if (target.size() != 1) r.fail("target", "expected one name, found " + std::to_string(target.size()));
  m.names_.target = target.front();
  const int h = r.integer("hidden", 1, kMaxHidden);
  const std::string per_input = std::to_string(n) + " numbers (one per input)";
  const std::string per_unit = std::to_string(h) + " numbers (one per hidden unit)";
  m.input_mean_ = vec(r.numbers("input_mean", n, per_input));
  m.input_std_ = vec(r.numbers("input_std", n, per_input));
  if (!(m.input_std_.array() > 0.0).all()) r.fail("input_std", "expected " + per_input + ", each > 0");
  m.output_mean_ = r.numbers("output_mean", 1, "one number").front();
  m.output_std_ = r.numbers("output_std", 1, "one number > 0").front();
  if (!(m.output_std_ > 0.0)) r.fail("output_std", "expected one number > 0");
  // W1 grows row by row as the file gives them: a file claiming a huge layer runs out of rows
  // before it can make us allocate for it
  std::vector<double> w1;
  for (int i = 0; i < h; ++i) {
    const std::vector<double> row = r.numbers("w1", n, per_input + ", row " + std::to_string(i + 1) + " of " + std::to_string(h));
    w1.insert(w1.end(), row.begin(), row.end());
  }
  m.w1_ = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
      w1.data(), h, static_cast<Eigen::Index>(n));
  m.b1_ = vec(r.numbers("b1", static_cast<std::size_t>(h), per_unit));
  m.w2_ = vec(r.numbers("w2", static_cast<std::size_t>(h), per_unit));
  m.b2_ = r.numbers("b2", 1, "one number").front();
  std::string rest;
  while (std::getline(in, rest)) {
    const auto hash = rest.find('#');
    if (hash != std::string::npos) rest.erase(hash);
    if (rest.find_first_not_of(" \t\r") != std::string::npos) r.fail("b2", "expected the end of the file after 'b2'");
  }
  return m;
}

ReluMlp ReluMlp::read_file(const std::string& path) {
  std::ifstream in(path);
  require_input(in.good(), "cannot open the weights file '" + path + "'");
  return read(in, path);
}

}  // namespace wb
