#include "montecarlo/factor_sampling.hpp"

#include <catch2/catch.hpp>
#include <set>

#include "core/error.hpp"

namespace wb {

TEST_CASE("a Latin hypercube puts one point in each of the n strata of every axis", "[montecarlo]") {
  const std::size_t n = 20, dims = 3;
  const auto points = unit_points(Sampling::kLatinHypercube, dims, n, 42);
  REQUIRE(points.size() == n);
  for (std::size_t d = 0; d < dims; ++d) {
    std::set<std::size_t> strata;
    for (const auto& p : points) {
      REQUIRE(p.size() == dims);
      REQUIRE(p[d] > 0.0);
      REQUIRE(p[d] < 1.0);
      strata.insert(static_cast<std::size_t>(p[d] * static_cast<double>(n)));
    }
    CHECK(strata.size() == n);  // every stratum once
  }
  CHECK(unit_points(Sampling::kLatinHypercube, dims, n, 42) == points);  // the same seed, the same design
  CHECK(unit_points(Sampling::kLatinHypercube, dims, n, 43) != points);
}

TEST_CASE("the Sobol design is the Sobol sequence without its origin", "[montecarlo]") {
  // The first points of the sequence in two dimensions (Bratley & Fox 1988): (1/2, 1/2), (3/4, 1/4),
  // (1/4, 3/4), (3/8, 3/8).
  const auto points = unit_points(Sampling::kSobol, 2, 4, 0);
  const std::vector<std::vector<double>> expected = {{0.5, 0.5}, {0.75, 0.25}, {0.25, 0.75}, {0.375, 0.375}};
  CHECK(points == expected);
}

TEST_CASE("random points are in the open unit cube, the same for the same seed", "[montecarlo]") {
  const auto points = unit_points(Sampling::kRandom, 2, 100, 7);
  for (const auto& p : points) {
    for (const double u : p) {
      REQUIRE(u > 0.0);
      REQUIRE(u < 1.0);
    }
  }
  CHECK(unit_points(Sampling::kRandom, 2, 100, 7) == points);
  CHECK(unit_points(Sampling::kRandom, 0, 3, 7).size() == 3);  // no sampled factor: empty points
}

TEST_CASE("each distribution's quantile function against its closed form", "[montecarlo]") {
  const FactorDistribution uniform{FactorDistribution::Kind::kUniform, 2.0, 6.0};
  CHECK(uniform.quantile(0.25) == 3.0);
  const FactorDistribution normal{FactorDistribution::Kind::kNormal, 10.0, 2.0};
  CHECK(normal.quantile(0.5) == Approx(10.0));
  CHECK(normal.quantile(0.975) == Approx(10.0 + 2.0 * 1.959963985).epsilon(1e-9));
  const FactorDistribution lognormal{FactorDistribution::Kind::kLogNormal, 0.0, 0.1};
  CHECK(lognormal.quantile(0.5) == Approx(1.0));
  CHECK(lognormal.quantile(0.8413447461) == Approx(std::exp(0.1)).epsilon(1e-8));  // one σ above the median
}

TEST_CASE("a sampling is named random, latin_hypercube or sobol", "[montecarlo]") {
  CHECK(sampling_named("sobol") == Sampling::kSobol);
  CHECK_THROWS_WITH(sampling_named("halton"), "'halton' is not a sampling; expected random, latin_hypercube or sobol");
}

}  // namespace wb
