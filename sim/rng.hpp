#pragma once
// Deterministic random numbers (docs/model.md, "Noise"): one engine type (pcg32) and our own
// distribution functions, so a seed gives the same numbers with every standard library,
// build type and thread count.
#include <cstdint>
#include <pcg_random.hpp>
#include <string>

namespace automode::sim {

// Stream ids derived from a run's seed. Every robot has its own streams, so the draws of
// one robot never shift when another robot's module draws more or fewer numbers.
enum class StreamKind : std::uint64_t {
  kPlacement = 1,     // initial poses
  kMedium = 2,        // unused: range-and-bearing draws are counter-based (sim/noise.hpp)
  kRobot = 3,         // a robot's wheel noise and its controller's draws
  kPerturbation = 4,  // a robot's fixed per-run perturbations (pseudo-reality models)
};

class Rng {
 public:
  // `seed` selects the sequence, `stream` one of 2^63 independent sequences for it.
  Rng(std::uint64_t seed, std::uint64_t stream);
  // The stream of `kind` for robot `robot` (ignored for the global kinds).
  static Rng for_stream(std::uint32_t seed, StreamKind kind, int robot = 0);

  std::uint32_t next_u32() { return engine_(); }
  // Uniform on [0, 1) from one 32-bit engine draw (resolution 2^-32, as ARGoS's).
  double uniform() { return static_cast<double>(engine_()) * (1.0 / 4294967296.0); }
  // Uniform on [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // Uniform integer in {0, ..., n-1}, unbiased (rejection); n >= 1.
  std::uint32_t uniform_int(std::uint32_t n);
  // True with probability p, from one 32-bit draw (p <= 0: never, p >= 1: always; both
  // still draw once).
  bool bernoulli(double p) { return static_cast<double>(engine_()) < p * 4294967296.0; }
  // Normal(mean, sd) by the polar Box–Muller method; keeps the second variate.
  double normal(double mean, double sd);

  // The whole state as text (the engine's, then the kept normal variate), and back: a
  // generator restored from state() draws what this one would (EvoStick's checkpoints,
  // docs/evostick.md). from_state throws std::invalid_argument on text state() did not write.
  std::string state() const;
  static Rng from_state(const std::string& text);

 private:
  Rng() = default;
  pcg32 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace automode::sim
