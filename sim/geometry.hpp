#pragma once
// Small 2-D geometry on the floor plane (metres, radians, counter-clockwise from +x).
#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

#include <Eigen/Core>

#include "sim/fast_math.hpp"

namespace automode::sim {

using Vec2 = Eigen::Vector2d;

inline constexpr double kPi = std::numbers::pi;

inline double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }
inline Vec2 unit(double angle) {
  const SinCos sc = sin_cos(angle);
  return {sc.cos, sc.sin};
}

// Wraps into [-pi, pi]. Angles a few turns out (the common case) take the fast path.
inline double wrap_signed(double a) {
  if (a >= -kPi && a <= kPi) return a;
  if (a > -7.0 * kPi && a < 7.0 * kPi) {
    while (a > kPi) a -= 2.0 * kPi;
    while (a < -kPi) a += 2.0 * kPi;
    return a;
  }
  return std::remainder(a, 2.0 * kPi);
}
// Wraps into [0, 2 pi).
inline double wrap_unsigned(double a) {
  a = std::fmod(a, 2.0 * kPi);
  return a < 0.0 ? a + 2.0 * kPi : a;
}

// A wall or obstacle: the set of floor points within `half_thickness` of the segment a-b
// (a capsule), standing `height` metres tall.
struct Wall {
  Vec2 a, b;
  double half_thickness = 0.0;
  double height = 0.0;
};

// Distance from p to the segment a-b.
inline double segment_distance(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  double t = len2 > 0.0 ? (p - a).dot(ab) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return (p - (a + t * ab)).norm();
}

// Closest point of the segment a-b to p.
inline Vec2 segment_closest(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  double t = len2 > 0.0 ? (p - a).dot(ab) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return a + t * ab;
}

// Smallest t >= 0 with |o + t d - c| = r, for a ray from o along d (any length), or none.
// A ray starting inside the circle hits at t = 0.
inline std::optional<double> ray_circle(const Vec2& o, const Vec2& d, const Vec2& c, double r) {
  const Vec2 oc = o - c;
  const double cc = oc.squaredNorm() - r * r;
  if (cc <= 0.0) return 0.0;
  const double a = d.squaredNorm();
  const double b = oc.dot(d);
  if (b >= 0.0) return std::nullopt;
  const double disc = b * b - a * cc;
  if (disc < 0.0) return std::nullopt;
  return (-b - std::sqrt(disc)) / a;
}

// Smallest t >= 0 at which the ray o + t d enters the wall's capsule, or none.
inline std::optional<double> ray_capsule(const Vec2& o, const Vec2& d, const Wall& w) {
  std::optional<double> best;
  auto keep = [&](std::optional<double> t) {
    if (t && (!best || *t < *best)) best = t;
  };
  keep(ray_circle(o, d, w.a, w.half_thickness));
  keep(ray_circle(o, d, w.b, w.half_thickness));
  const Vec2 ab = w.b - w.a;
  const double len = ab.norm();
  if (len > 0.0) {
    const Vec2 n(-ab.y() / len, ab.x() / len);
    const double denom_s = cross(d, ab);
    for (double side : {1.0, -1.0}) {
      const Vec2 a = w.a + side * w.half_thickness * n;
      // o + t d = a + s ab
      if (denom_s == 0.0) continue;
      const Vec2 ao = a - o;
      const double t = cross(ao, ab) / denom_s;
      const double s = cross(ao, d) / denom_s;
      if (t >= 0.0 && s >= 0.0 && s <= 1.0) keep(t);
    }
    // A ray starting inside the rectangular part.
    const double along = (o - w.a).dot(ab) / (len * len);
    if (along >= 0.0 && along <= 1.0 && std::abs((o - w.a).dot(n)) <= w.half_thickness) best = 0.0;
  }
  return best;
}

}  // namespace automode::sim
