#pragma once
/// @file
/// Sampled factors of a study: a distribution per factor, and the points in the unit cube each
/// cell's replicates take, by one of three designs.
///
/// - random: independent uniform draws (stream `study.sample` of the cell's seed);
/// - latin_hypercube: n points whose projection on every axis has one point in each of the n equal
///   strata (McKay, Beckman & Conover 1979), strata paired by random permutations;
/// - sobol: the first n points of the Sobol sequence after the origin (Boost.Random's
///   direction numbers), the same in every cell, so cells differ by their grid levels alone.
/// A unit point u becomes a value by the distribution's quantile function.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace wb {

/// How a study places its sampled factors' points.
enum class Sampling {
  kRandom,          ///< independent uniform draws
  kLatinHypercube,  ///< one draw per equal-probability stratum of every axis
  kSobol,           ///< the Sobol sequence
};

/// The design named `name` ("random", "latin_hypercube", "sobol"); InputError otherwise.
Sampling sampling_named(const std::string& name);

/// A sampled factor's distribution.
struct FactorDistribution {
  enum class Kind {
    kUniform,    ///< uniform on [a, b], a < b
    kNormal,     ///< normal with mean a and standard deviation b > 0
    kLogNormal,  ///< exp of a normal with mean a and standard deviation b > 0 (of ln x)
  };
  Kind kind = Kind::kUniform;
  double a = 0.0;
  double b = 1.0;
  /// The value at probability u in (0, 1).
  double quantile(double u) const;
};

/// `n` points in the open unit cube of `dims` dimensions by `sampling`, seeded by `seed` (random
/// and Latin hypercube). Row r is replicate r's point.
std::vector<std::vector<double>> unit_points(Sampling sampling, std::size_t dims, std::size_t n, std::uint64_t seed);

}  // namespace wb
