#include "montecarlo/factor_sampling.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <boost/math/distributions/normal.hpp>
#include <boost/random/sobol.hpp>

#include "core/error.hpp"
#include "core/random_stream.hpp"

namespace wb {
namespace {

// Uniform in (0, 1): a draw of exactly 0 would put a normal's quantile at −∞.
double open_uniform(RandomStream& random) {
  double u = 0.0;
  while (u == 0.0) u = random.uniform();
  return u;
}

std::vector<std::vector<double>> random_points(std::size_t dims, std::size_t n, std::uint64_t seed) {
  RandomStream random(seed, "study.sample");
  std::vector<std::vector<double>> points(n, std::vector<double>(dims));
  for (auto& point : points) {
    for (double& u : point) u = open_uniform(random);
  }
  return points;
}

std::vector<std::vector<double>> latin_hypercube_points(std::size_t dims, std::size_t n, std::uint64_t seed) {
  RandomStream random(seed, "study.latin_hypercube");
  std::vector<std::vector<double>> points(n, std::vector<double>(dims));
  std::vector<std::size_t> strata(n);
  for (std::size_t d = 0; d < dims; ++d) {
    std::iota(strata.begin(), strata.end(), 0);
    for (std::size_t i = n; i > 1; --i) {  // Fisher–Yates, on this project's own generator
      std::swap(strata[i - 1], strata[static_cast<std::size_t>(random.uniform() * static_cast<double>(i))]);
    }
    for (std::size_t r = 0; r < n; ++r) {
      // (k + u)/n rounds to 1 for u within an ulp of 1: kept inside, where every quantile is finite
      points[r][d] = std::min((static_cast<double>(strata[r]) + open_uniform(random)) / static_cast<double>(n), std::nextafter(1.0, 0.0));
    }
  }
  return points;
}

std::vector<std::vector<double>> sobol_points(std::size_t dims, std::size_t n) {
  // Boost's sequence leaves out the origin (on the boundary, where a normal's quantile is infinite).
  boost::random::sobol sequence(dims);
  const double scale = static_cast<double>(boost::random::sobol::max()) + 1.0;  // its integers as fractions
  std::vector<std::vector<double>> points(n, std::vector<double>(dims));
  for (auto& point : points) {
    for (double& u : point) u = static_cast<double>(sequence()) / scale;
  }
  return points;
}

}  // namespace

Sampling sampling_named(const std::string& name) {
  if (name == "random") return Sampling::kRandom;
  if (name == "latin_hypercube") return Sampling::kLatinHypercube;
  if (name == "sobol") return Sampling::kSobol;
  throw InputError("'" + name + "' is not a sampling; expected random, latin_hypercube or sobol");
}

double FactorDistribution::quantile(double u) const {
  switch (kind) {
    case Kind::kUniform: return a + u * (b - a);
    case Kind::kNormal: return boost::math::quantile(boost::math::normal(a, b), u);
    case Kind::kLogNormal: return std::exp(boost::math::quantile(boost::math::normal(a, b), u));
  }
  WB_CHECK(false, "distribution kind");
}

std::vector<std::vector<double>> unit_points(Sampling sampling, std::size_t dims, std::size_t n, std::uint64_t seed) {
  if (dims == 0) return std::vector<std::vector<double>>(n);
  switch (sampling) {
    case Sampling::kRandom: return random_points(dims, n, seed);
    case Sampling::kLatinHypercube: return latin_hypercube_points(dims, n, seed);
    case Sampling::kSobol: return sobol_points(dims, n);
  }
  WB_CHECK(false, "sampling kind");
}

}  // namespace wb
