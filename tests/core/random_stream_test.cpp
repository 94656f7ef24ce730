#include "core/random_stream.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace wb {
namespace {

std::vector<std::uint64_t> draw_u64(RandomStream& stream, int count) {
  std::vector<std::uint64_t> out;
  for (int i = 0; i < count; ++i) out.push_back(stream.next_u64());
  return out;
}

/// Number of positions where two sequences agree (two independent 64-bit streams agree with
/// probability 2^-64 per draw, so any agreement at all means they are not independent).
int count_equal(const std::vector<std::uint64_t>& a, const std::vector<std::uint64_t>& b) {
  int equal = 0;
  for (std::size_t i = 0; i < a.size(); ++i) equal += a[i] == b[i] ? 1 : 0;
  return equal;
}

constexpr int kDraws = 100000;

}  // namespace

TEST_CASE("the same seed gives the same sequence", "[random_stream]") {
  RandomStream a(/* seed = */ 12345);
  RandomStream b(/* seed = */ 12345);
  CHECK(draw_u64(a, 1000) == draw_u64(b, 1000));

  RandomStream named_a(/* run_seed = */ 99, "wheel_speed_noise");
  RandomStream named_b(/* run_seed = */ 99, "wheel_speed_noise");
  for (int i = 0; i < 1000; ++i) REQUIRE(named_a.normal() == named_b.normal());
}

TEST_CASE("different stream names give different sequences", "[random_stream]") {
  const std::uint64_t run_seed = derive_run_seed(/* master_seed = */ 7, /* run_index = */ 0);
  RandomStream wheel(run_seed, "wheel_speed_noise");
  RandomStream engine(run_seed, "engine_speed_noise");
  RandomStream wheel2(run_seed, "wheel_speed_noisf");  // one character apart
  const auto w = draw_u64(wheel, 1000);
  CHECK(count_equal(w, draw_u64(engine, 1000)) == 0);
  CHECK(count_equal(w, draw_u64(wheel2, 1000)) == 0);
  CHECK(derive_stream_seed(run_seed, "a") != derive_stream_seed(run_seed, "b"));
  CHECK(derive_stream_seed(run_seed, "") != derive_stream_seed(run_seed + 1, ""));
}

TEST_CASE("different run indices give different run seeds and sequences", "[random_stream]") {
  std::vector<std::uint64_t> seeds;
  for (std::uint64_t i = 0; i < 1000; ++i) seeds.push_back(derive_run_seed(/* master_seed = */ 2024, i));
  for (std::size_t i = 0; i < seeds.size(); ++i) {
    for (std::size_t j = i + 1; j < seeds.size(); ++j) REQUIRE(seeds[i] != seeds[j]);
  }
  RandomStream run0(seeds[0], "grade_noise");
  RandomStream run1(seeds[1], "grade_noise");
  CHECK(count_equal(draw_u64(run0, 1000), draw_u64(run1, 1000)) == 0);
  // Different master seeds with the same run index differ too.
  CHECK(derive_run_seed(1, 5) != derive_run_seed(2, 5));
}

// Published test vectors pin the generators themselves: the same numbers with every compiler and
// standard library, and a study's seeds keep their meaning from one release to the next.
TEST_CASE("SplitMix64 and xoshiro256** give their published reference outputs", "[random_stream]") {
  // SplitMix64 (Steele, Lea & Flood 2014; Vigna's splitmix64.c) from the state 1234567: mix64 is
  // its output function of state + k·0x9E3779B97F4A7C15.
  const std::uint64_t splitmix[] = {6457827717110365317ull, 3203168211198807973ull, 9817491932198370423ull,
                                    4593380528125082431ull, 16408922859458223821ull};
  std::uint64_t state = 1234567;
  for (const std::uint64_t expected : splitmix) {
    CHECK(mix64(state) == expected);
    state += 0x9E3779B97F4A7C15ull;
  }
  // xoshiro256** (Blackman & Vigna 2018, xoshiro256starstar.c) from the state {1, 2, 3, 4}.
  const std::vector<std::uint64_t> xoshiro = {11520ull, 0ull, 1509978240ull, 1215971899390074240ull,
                                              1216172134540287360ull, 607988272756665600ull,
                                              16172922978634559625ull, 8476171486693032832ull,
                                              10595114339597558777ull, 2904607092377533576ull};
  RandomStream stream = RandomStream::from_state({1, 2, 3, 4});
  CHECK(draw_u64(stream, 10) == xoshiro);
}

// The derivations on top, against an independent transcription of the algorithms in Python
// (FNV-1a 64 for names, the 53-bit uniform, the polar method): fixed values, not self-comparisons.
TEST_CASE("run seeds, stream seeds and draws have pinned values", "[random_stream]") {
  CHECK(derive_run_seed(2024, 17) == 3045344183574085608ull);
  CHECK(derive_stream_seed(3045344183574085608ull, "sensor.wheel_speed") == 7484173165158883996ull);
  RandomStream raw(/* seed = */ 12345);
  CHECK(draw_u64(raw, 3) == std::vector<std::uint64_t>{3238892367291484634ull, 15446493550521010335ull,
                                                       10010523685694019110ull});
  RandomStream uniform(/* seed = */ 12345);
  CHECK(uniform.uniform() == 0.17558070705320727);
  CHECK(uniform.uniform() == 0.8373560932379106);
  // sqrt is exact by IEEE 754, log is not: a standard library may differ in the last bit or two.
  RandomStream normal(/* seed = */ 12345);
  CHECK(normal.normal() == Approx(-0.3563214738864511).epsilon(1e-14));
  CHECK(normal.normal() == Approx(0.37053043077441833).epsilon(1e-14));
  CHECK(normal.normal() == Approx(0.8173167881463644).epsilon(1e-14));
}

TEST_CASE("derive_run_seed fits in 63 bits", "[random_stream]") {
  constexpr std::uint64_t kLimit = std::uint64_t{1} << 63;
  const std::uint64_t masters[] = {0, 1, 42, 0x7FFFFFFFFFFFFFFFull, std::numeric_limits<std::uint64_t>::max()};
  bool saw_bit_62 = false;  // the range is used: the top allowed bit is set for about half the seeds
  for (const std::uint64_t master : masters) {
    for (std::uint64_t i = 0; i < 2000; ++i) {
      const std::uint64_t seed = derive_run_seed(master, i);
      REQUIRE(seed < kLimit);
      saw_bit_62 = saw_bit_62 || (seed >> 62) != 0;
    }
    REQUIRE(derive_run_seed(master, std::numeric_limits<std::uint64_t>::max()) < kLimit);
  }
  CHECK(saw_bit_62);
}

TEST_CASE("uniform lies between 0 inclusive and 1 exclusive with mean 1/2", "[random_stream]") {
  RandomStream stream(/* seed = */ 1);
  double sum = 0.0;
  for (int i = 0; i < kDraws; ++i) {
    const double u = stream.uniform();
    REQUIRE(u >= 0.0);
    REQUIRE(u < 1.0);
    sum += u;
  }
  // U(0, 1) has variance 1/12, so the mean of N draws has standard error sqrt(1/(12 N)) ≈ 9.1e-4;
  // 5 standard errors fail a correct generator with probability ≈ 6e-7.
  const double standard_error = std::sqrt(1.0 / (12.0 * kDraws));
  CHECK(std::abs(sum / kDraws - 0.5) < 5.0 * standard_error);
}

TEST_CASE("normal draws have mean 0 and variance 1", "[random_stream]") {
  // For N i.i.d. N(0, σ²) draws: the sample mean has standard error σ/√N, and the sample variance
  // s² has Var(s²) = (μ4 − σ⁴)/N + O(1/N²) = 2σ⁴/N (μ4 = 3σ⁴ for a normal), so standard error
  // σ²·√(2/N). With N = 100000 and σ = 1: 3.2e-3 and 4.5e-3. A bound of 5 standard errors fails
  // a correct generator with probability ≈ 6e-7 per check; the seed is fixed, so the test is
  // deterministic and these bounds only say how far from the truth a correct stream may land.
  const double sigma = GENERATE(1.0, 2.5);
  CAPTURE(sigma);
  RandomStream stream(/* seed = */ 2);
  double sum = 0.0, sum_sq = 0.0;
  for (int i = 0; i < kDraws; ++i) {
    const double x = sigma == 1.0 ? stream.normal() : stream.normal(sigma);
    REQUIRE(std::isfinite(x));
    sum += x;
    sum_sq += x * x;
  }
  const double n = kDraws;
  const double mean = sum / n;
  const double variance = (sum_sq - n * mean * mean) / (n - 1.0);
  CHECK(std::abs(mean) < 5.0 * sigma / std::sqrt(n));
  CHECK(std::abs(variance - sigma * sigma) < 5.0 * sigma * sigma * std::sqrt(2.0 / n));
}

TEST_CASE("normal(0) returns exactly 0 and draws nothing", "[random_stream]") {
  RandomStream used(/* seed = */ 77);
  RandomStream fresh(/* seed = */ 77);
  for (int i = 0; i < 5; ++i) REQUIRE(used.normal(0.0) == 0.0);
  // No draw consumed: the next values equal those of a fresh stream, both raw and normal.
  CHECK(used.next_u64() == fresh.next_u64());
  CHECK(used.uniform() == fresh.uniform());
  // Also with a spare normal pending (the polar method makes two at a time): normal(0) keeps it.
  const double first = used.normal();
  REQUIRE(fresh.normal() == first);
  CHECK(used.normal(0.0) == 0.0);
  CHECK(used.normal() == fresh.normal());
  CHECK(used.normal() == fresh.normal());
}

}  // namespace wb
