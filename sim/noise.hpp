#pragma once
// Counter-based sensor noise (docs/model.md, "Noise"): every sensor noise value and every
// range-and-bearing loss draw is a pure function of (run seed, robot, device, step,
// channel), not the next number of a sequential stream. So a draw never depends on what
// was computed before it, and a device that is not read can be skipped (sensing on
// demand) without changing any other value of the run.
//
// The function: a 64-bit key per (seed, robot, device, step) through SplitMix64's
// finaliser, then channel c gives finaliser(key + (c + 1) * golden gamma), which is
// SplitMix64's own output sequence started at the key (tests/sim/noise_test.cpp checks
// the moments, uniformity and independence of neighbouring counters).
#include <cmath>
#include <cstdint>

namespace automode::sim {

// The devices that draw counter-based noise; the value is part of the key.
enum class NoiseDevice : std::uint64_t {
  kProximity = 1,
  kLight = 2,
  kGround = 3,
  kRabLoss = 4,    // 32-bit word: the sender's id
  kRabPacket = 5,  // per draw slot q of sender j: channels 2 (j 2^16 + q) (+ 1 for normals)
};

// SplitMix64's finaliser (Stafford's variant 13): a bijection of 64-bit words whose output
// bits each depend on every input bit.
inline std::uint64_t mix64(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

inline constexpr std::uint64_t kGoldenGamma = 0x9e3779b97f4a7c15ULL;

// The draws of one (seed, robot, device, step): channel -> value.
class NoiseStream {
 public:
  explicit NoiseStream(std::uint64_t key) : key_(key) {}

  std::uint64_t bits(std::uint64_t channel) const {
    return mix64(key_ + (channel + 1) * kGoldenGamma);
  }
  // Uniform on [0, 1) with 53 random bits.
  double uniform(std::uint64_t channel) const {
    return static_cast<double>(bits(channel) >> 11) * 0x1p-53;
  }
  // Uniform on [lo, hi).
  double uniform(std::uint64_t channel, double lo, double hi) const {
    return lo + (hi - lo) * uniform(channel);
  }
  // The 32-bit word k: a half of bits(k / 2) (the high half for even k), so devices that
  // draw many values hash once per two.
  std::uint32_t word(std::uint64_t k) const {
    const std::uint64_t b = bits(k >> 1);
    return static_cast<std::uint32_t>(k & 1 ? b : b >> 32);
  }
  // out[k] = uniform on [lo, hi) from word k (32 random bits, as ARGoS's), k < n.
  void fill_uniform(double lo, double hi, double* out, int n) const {
    const double scale = (hi - lo) * 0x1p-32;
    for (int j = 0; 2 * j < n; ++j) {
      const std::uint64_t b = bits(static_cast<std::uint64_t>(j));
      out[2 * j] = lo + scale * static_cast<double>(b >> 32);
      if (2 * j + 1 < n) out[2 * j + 1] = lo + scale * static_cast<double>(b & 0xffffffffULL);
    }
  }
  // True with probability p from word k (p <= 0: never, p >= 1: always).
  bool bernoulli(std::uint64_t k, double p) const {
    return static_cast<double>(word(k)) < p * 4294967296.0;
  }
  // Standard normal by Box-Muller from channels 2c and 2c + 1.
  double normal(std::uint64_t channel) const {
    const double u = 1.0 - uniform(2 * channel);  // (0, 1]: log(u) is finite
    const double v = uniform(2 * channel + 1);
    return std::sqrt(-2.0 * std::log(u)) * std::cos(2.0 * 3.14159265358979323846 * v);
  }

 private:
  std::uint64_t key_;
};

// The noise of one run.
class CounterNoise {
 public:
  explicit CounterNoise(std::uint32_t seed) : seed_key_(mix64(seed ^ 0x6a09e667f3bcc909ULL)) {}

  // Robot ids below 2^28 and steps below 2^32 give distinct keys for a seed.
  NoiseStream stream(int robot, NoiseDevice device, int step) const {
    const std::uint64_t counter = (static_cast<std::uint64_t>(robot) << 36) |
                                  (static_cast<std::uint64_t>(device) << 32) |
                                  static_cast<std::uint32_t>(step);
    return NoiseStream(mix64(seed_key_ ^ counter));
  }

 private:
  std::uint64_t seed_key_;
};

}  // namespace automode::sim
