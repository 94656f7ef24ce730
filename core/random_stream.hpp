#pragma once
/// @file
/// Seeded random streams (docs/conventions.md, Randomness). A study has one master seed; run i draws its seed
/// from (master, i); each component draws from its own stream named after it, so adding a component
/// or reordering draws in one component never changes another's numbers. The generator and the
/// normal transform are written out here (not std::normal_distribution) so the numbers are the same
/// with every standard library.

#include <array>
#include <cstdint>
#include <string_view>

namespace wb {

/// SplitMix64 finaliser: a bijective 64-bit mix (Steele, Lea & Flood 2014).
std::uint64_t mix64(std::uint64_t x);

/// Seed of run `run_index` of a study whose master seed is `master_seed` (63 bits).
std::uint64_t derive_run_seed(std::uint64_t master_seed, std::uint64_t run_index);

/// Seed of the stream called `name` within a run seeded `run_seed` (FNV-1a of the name, mixed).
std::uint64_t derive_stream_seed(std::uint64_t run_seed, std::string_view name);

/// One named random stream: xoshiro256** (Blackman & Vigna 2018) seeded through SplitMix64.
class RandomStream {
 public:
  /// A stream whose state is derived from `seed`.
  explicit RandomStream(std::uint64_t seed);
  /// The stream `name` of the run seeded `run_seed`.
  RandomStream(std::uint64_t run_seed, std::string_view name);
  /// A stream whose xoshiro256** state is `state` as it is (not all zero): for the published
  /// reference vectors.
  static RandomStream from_state(const std::array<std::uint64_t, 4>& state);

  /// Next raw 64-bit value.
  std::uint64_t next_u64();
  /// Uniform in [0, 1), 53 bits.
  double uniform();
  /// Standard normal N(0, 1) by the polar Marsaglia method.
  double normal();
  /// N(0, sigma²); returns exactly 0 without drawing when sigma is 0, so noise-free runs stay exact.
  double normal(double sigma);

 private:
  RandomStream() = default;
  std::array<std::uint64_t, 4> s_{};
  double spare_normal_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace wb
