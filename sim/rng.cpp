#include "sim/rng.hpp"

#include <bit>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace automode::sim {

Rng::Rng(std::uint64_t seed, std::uint64_t stream) : engine_(seed, stream) {}

Rng Rng::for_stream(std::uint32_t seed, StreamKind kind, int robot) {
  // Low bits carry the kind, the rest the robot: distinct (kind, robot) give distinct streams.
  const auto stream = (static_cast<std::uint64_t>(robot) << 3) | static_cast<std::uint64_t>(kind);
  return Rng(seed, stream);
}

std::uint32_t Rng::uniform_int(std::uint32_t n) {
  // Lemire's multiply-and-reject: unbiased, usually one draw.
  std::uint64_t m = static_cast<std::uint64_t>(engine_()) * n;
  auto low = static_cast<std::uint32_t>(m);
  if (low < n) {
    const std::uint32_t threshold = static_cast<std::uint32_t>(-n) % n;
    while (low < threshold) {
      m = static_cast<std::uint64_t>(engine_()) * n;
      low = static_cast<std::uint32_t>(m);
    }
  }
  return static_cast<std::uint32_t>(m >> 32);
}

double Rng::normal(double mean, double sd) {
  if (has_spare_) {
    has_spare_ = false;
    return mean + sd * spare_;
  }
  double u, v, s;
  do {
    u = 2.0 * uniform() - 1.0;
    v = 2.0 * uniform() - 1.0;
    s = u * u + v * v;
  } while (s >= 1.0 || s == 0.0);
  const double f = std::sqrt(-2.0 * std::log(s) / s);
  spare_ = v * f;
  has_spare_ = true;
  return mean + sd * u * f;
}

std::string Rng::state() const {
  std::ostringstream out;
  out << engine_ << ' ' << (has_spare_ ? 1 : 0) << ' ' << std::bit_cast<std::uint64_t>(spare_);
  return out.str();
}

Rng Rng::from_state(const std::string& text) {
  Rng rng;
  std::istringstream in(text);
  int has_spare = 0;
  std::uint64_t spare_bits = 0;
  in >> rng.engine_ >> has_spare >> spare_bits;
  std::string rest;
  if (in.fail() || (has_spare != 0 && has_spare != 1) || (in >> rest))
    throw std::invalid_argument("not a random number generator's state");
  rng.has_spare_ = has_spare == 1;
  rng.spare_ = std::bit_cast<double>(spare_bits);
  return rng;
}

}  // namespace automode::sim
