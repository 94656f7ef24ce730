#include "core/random_stream.hpp"

#include <cmath>

#include "core/error.hpp"

namespace wb {

std::uint64_t mix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

std::uint64_t derive_run_seed(std::uint64_t master_seed, std::uint64_t run_index) {
  // 63 bits, so a run's seed can be written into a scenario file (TOML integers are signed 64-bit).
  return mix64(mix64(master_seed) ^ mix64(run_index + 0x632BE59BD9B4E019ull)) >> 1;
}

std::uint64_t derive_stream_seed(std::uint64_t run_seed, std::string_view name) {
  std::uint64_t h = 0xCBF29CE484222325ull;  // FNV-1a 64
  for (const char c : name) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001B3ull;
  }
  return mix64(run_seed ^ h);
}

RandomStream::RandomStream(std::uint64_t seed) {
  for (auto& word : s_) {
    seed = mix64(seed);
    word = seed;
  }
}

RandomStream::RandomStream(std::uint64_t run_seed, std::string_view name)
    : RandomStream(derive_stream_seed(run_seed, name)) {}

RandomStream RandomStream::from_state(const std::array<std::uint64_t, 4>& state) {
  WB_CHECK(state != (std::array<std::uint64_t, 4>{}), "the all-zero state is xoshiro256**'s fixed point");
  RandomStream stream;
  stream.s_ = state;
  return stream;
}

std::uint64_t RandomStream::next_u64() {
  const auto rotl = [](std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); };
  const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
  const std::uint64_t t = s_[1] << 17;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = rotl(s_[3], 45);
  return result;
}

double RandomStream::uniform() { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }

double RandomStream::normal() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_normal_;
  }
  double u, v, s;
  do {
    u = 2.0 * uniform() - 1.0;
    v = 2.0 * uniform() - 1.0;
    s = u * u + v * v;
  } while (s >= 1.0 || s == 0.0);
  const double scale = std::sqrt(-2.0 * std::log(s) / s);
  spare_normal_ = v * scale;
  has_spare_ = true;
  return u * scale;
}

double RandomStream::normal(double sigma) { return sigma == 0.0 ? 0.0 : sigma * normal(); }

}  // namespace wb
