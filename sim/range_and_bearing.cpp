#include "sim/range_and_bearing.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace automode::sim {

namespace {

double clamp01(double v) { return std::clamp(v, 0.0, 1.0); }

// ARGoS's Interpolate: linear through the table's column `col`, the first and last segments
// extended beyond the ends.
double interpolate(const std::vector<std::array<double, 3>>& table, std::size_t col, double x) {
  std::size_t k = 1;
  while (k + 1 < table.size() && table[k][0] < x) ++k;
  const auto& a = table[k - 1];
  const auto& b = table[k];
  return a[col] + (b[col] - a[col]) * (x - a[0]) / (b[0] - a[0]);
}

}  // namespace

RangeAndBearing::RangeAndBearing(const Mission& mission, const Model& model,
                                 const PerturbationSwitches& on, bool lossy)
    : mission_(mission),
      model_(model),
      robots_(mission.robot_count),
      on_(on),
      lossy_(lossy),
      by_distance_(!model.rab_loss_by_distance.empty()),
      perturbed_(on.rab_range_map || on.rab_range_gain || on.rab_bearing_offset ||
                 model.rab_bearing_noise > 0.0 || model.rab_position_noise > 0.0 ||
                 model.rab_range_noise.enabled) {}

double RangeAndBearing::loss_probability(const Perturbation& pt, double distance) const {
  const auto& points = model_.rab_loss_by_distance;
  double p = points.back()[1];
  if (distance <= points.front()[0]) {
    p = points.front()[1];
  } else {
    for (std::size_t k = 1; k < points.size(); ++k) {
      if (distance < points[k][0]) {
        const auto& a = points[k - 1];
        const auto& b = points[k];
        p = a[1] + (b[1] - a[1]) * (distance - a[0]) / (b[0] - a[0]);
        break;
      }
    }
  }
  if (on_.rab_loss_offset) p += pt.rab_loss_offset;
  return clamp01(p);
}

void RangeAndBearing::route(const Pose& pose, double c, double s, std::span<const Neighbour> near,
                            const Perturbation& pt, const NoiseStream& loss_draws,
                            const NoiseStream& packet, std::vector<RabMessage>& box) const {
  box.clear();
  const double range2 = model_.rab_range * model_.rab_range;
  const double r2 = model_.radius * model_.radius;
  const double loss = on_.rab_loss_offset ? clamp01(model_.rab_loss + pt.rab_loss_offset)
                                          : model_.rab_loss;
  const bool lossy = lossy_ && (loss > 0.0 || by_distance_);
  const double loss_threshold = loss * 4294967296.0;  // a message is lost when its word is below
  // Pass 1, without branches: the senders in range whose message is not lost. The loss
  // word of sender j is a half of the hash of j / 2 (NoiseStream::word); for a few robots
  // all words are made at once, two per hash.
  const std::size_t n = near.size();
  if (survivors_.size() < n) survivors_.resize(n);
  std::size_t kept = 0;
  std::array<std::uint32_t, 2 * kAllWords> words;
  const bool all_words = lossy && !by_distance_ && robots_ <= 2 * kAllWords;
  if (all_words) {
    for (int j = 0; 2 * j < robots_; ++j) {
      const std::uint64_t b = loss_draws.bits(static_cast<std::uint64_t>(j));
      words[static_cast<std::size_t>(2 * j)] = static_cast<std::uint32_t>(b >> 32);
      words[static_cast<std::size_t>(2 * j + 1)] = static_cast<std::uint32_t>(b);
    }
  }
  for (std::size_t k = 0; k < n; ++k) {
    const Neighbour& nb = near[k];
    bool heard = nb.d2 < range2;
    if (all_words) {
      heard = heard && static_cast<double>(words[static_cast<std::size_t>(nb.id)]) >= loss_threshold;
    } else if (lossy) {
      const double threshold = by_distance_
                                   ? loss_probability(pt, std::sqrt(nb.d2)) * 4294967296.0
                                   : loss_threshold;
      heard = heard && static_cast<double>(loss_draws.word(static_cast<std::uint64_t>(nb.id))) >=
                           threshold;
    }
    survivors_[kept] = static_cast<std::uint32_t>(k);
    kept += heard;
  }
  // Pass 2: line of sight for the messages that arrived.
  for (std::size_t q = 0; q < kept; ++q) {
    const Neighbour& nb = near[survivors_[q]];
    // Only robots closer than the sender can stand between it and the receiver: k blocks
    // when it is ahead of the receiver along the segment and its disc cuts it, i.e. its
    // squared distance to the segment's line, k.d2 - proj^2 / nb.d2, is below r^2.
    bool blocked = false;
    for (const Neighbour& k : near) {
      const double proj = k.dx * nb.dx + k.dy * nb.dy;
      if (k.d2 < nb.d2 && proj > 0.0 && k.d2 * nb.d2 - proj * proj < r2 * nb.d2) {
        blocked = true;
        break;
      }
    }
    if (!blocked && mission_.has_obstacles) {
      const Vec2 a(pose.x, pose.y), b(pose.x + nb.dx, pose.y + nb.dy);
      for (std::size_t w = static_cast<std::size_t>(mission_.arena_sides);
           w < mission_.walls.size() && !blocked; ++w) {
        auto t = ray_capsule(a, b - a, mission_.walls[w]);
        blocked = t && *t <= 1.0;
      }
    }
    if (blocked) continue;
    if (perturbed_) {
      box.push_back(perturbed_message(nb, c, s, pt, packet));
    } else {
      // The sender's direction turned into the receiver's frame.
      const double d = std::sqrt(nb.d2);
      box.push_back(RabMessage::towards(nb.id, 100.0 * d - model_.rab_range_offset,
                                        nb.dx * c + nb.dy * s, nb.dy * c - nb.dx * s, d));
    }
  }
}

// The reference message, then in this order (each only when on): the sender's position
// jitter, the empirical range noise, the receiver's range map and range gain, its bearing
// offset and the bearing noise.
RabMessage RangeAndBearing::perturbed_message(const Neighbour& nb, double c, double s,
                                              const Perturbation& pt,
                                              const NoiseStream& packet) const {
  // Each draw of this packet takes the next slot: a uniform one channel, a normal two.
  std::uint64_t slot = static_cast<std::uint64_t>(nb.id) << 16;
  auto uniform = [&](double lo, double hi) { return packet.uniform(2 * slot++, lo, hi); };
  auto normal = [&](double mean, double sd) { return mean + sd * packet.normal(slot++); };
  double x = nb.dx, y = nb.dy, distance = 0.0;
  if (model_.rab_position_noise > 0.0) {
    const double length = normal(0.0, model_.rab_position_noise);
    const double inclination = uniform(0.0, kPi);
    const double azimuth = uniform(0.0, 2.0 * kPi);
    x += length * std::sin(inclination) * std::cos(azimuth);
    y += length * std::sin(inclination) * std::sin(azimuth);
    const double z = length * std::cos(inclination);
    distance = std::sqrt(x * x + y * y + z * z);
  } else {
    distance = std::sqrt(nb.d2);
  }
  double range = 100.0 * distance - model_.rab_range_offset;
  if (model_.rab_range_noise.enabled) {
    const RangeNoiseModel& rn = model_.rab_range_noise;
    const double mu = interpolate(rn.table, 1, range);
    const double sigma = interpolate(rn.table, 2, range);
    const double power = std::exp(normal(mu, sigma));
    range = std::max(std::exp(rn.a + rn.b * power), 0.0);
  }
  if (on_.rab_range_map) range = distort(range, pt.rab_range_map, 100.0);
  if (on_.rab_range_gain) range *= pt.rab_range_gain;
  // The direction in the receiver's frame as the reference takes it, then turned by the
  // bearing offset and noise.
  RabMessage m = RabMessage::towards(nb.id, range, x * c + y * s, y * c - x * s,
                                     std::sqrt(x * x + y * y));
  double turn = 0.0;
  if (on_.rab_bearing_offset) turn += pt.rab_bearing_offset;
  if (model_.rab_bearing_noise > 0.0) {
    double noise = 0.0;
    do {
      noise = normal(0.0, model_.rab_bearing_noise);
    } while (std::abs(noise) > model_.rab_bearing_noise_limit);
    turn += noise;
  }
  if (turn != 0.0) {
    const double tc = std::cos(turn), ts = std::sin(turn);
    const double ux = m.ux * tc - m.uy * ts, uy = m.ux * ts + m.uy * tc;
    m.ux = ux;
    m.uy = uy;
  }
  return m;
}

}  // namespace automode::sim
