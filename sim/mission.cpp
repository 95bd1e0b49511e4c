#include "sim/mission.hpp"

#include <algorithm>
#include <cmath>

#include "base/numbers.hpp"
#include "sim/error.hpp"
#include "sim/toml_reader.hpp"

namespace automode::sim {

bool Polygon::contains(const Vec2& p) const {
  // Even-odd rule.
  bool inside = false;
  const std::size_t n = vertices.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Vec2& a = vertices[i];
    const Vec2& b = vertices[j];
    if ((a.y() > p.y()) != (b.y() > p.y())) {
      const double x = (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x();
      if (p.x() < x) inside = !inside;
    }
  }
  return inside;
}

bool contains(const Shape& shape, const Vec2& p) {
  return std::visit([&](const auto& s) { return s.contains(p); }, shape);
}

double Mission::arena_apothem() const {
  return arena_side / (2.0 * std::tan(kPi / arena_sides));
}

double Mission::floor_at(const Vec2& p) const {
  for (auto it = patches.rbegin(); it != patches.rend(); ++it) {
    if (contains(it->shape, p)) return it->grey;
  }
  return floor_grey;
}

namespace {

// Every length and coordinate of a mission, in metres, is at most this in magnitude (the
// reference arena is 2.5 m across): larger values overflow what is derived from them (the
// arena's extent, the neighbour grid's cells).
constexpr double kMaxLength = 1e4;

void check_coordinate(TomlReader& r, std::string_view key, double v) {
  if (!std::isfinite(v)) r.fail(key, "every coordinate must be a finite number");
  if (std::abs(v) > kMaxLength) r.fail(key, "every coordinate must be at most 10^4 m in magnitude");
}

Vec2 point(TomlReader& r, std::string_view key) {
  const auto a = r.fixed<2>(key);
  for (const double v : a) check_coordinate(r, key, v);
  return {a[0], a[1]};
}

// A length in metres: > 0 and at most 10^4 m.
double length(TomlReader& r, std::string_view key) {
  const double v = r.positive(key);
  if (v > kMaxLength) r.fail(key, "must be at most 10^4 m, got " + base::shortest(v));
  return v;
}

double grey(TomlReader& r, std::string_view key) {
  const toml::node* n = r.node(key);
  if (n == nullptr) r.fail(key, "missing");
  if (auto s = n->as_string()) {
    const std::string& v = s->get();
    if (v == "black") return kBlack;
    if (v == "gray" || v == "grey") return kGray;
    if (v == "white") return kWhite;
    r.fail(key, "must be \"black\", \"gray\", \"white\" or a grey level in [0, 1], got \"" + v +
                    "\"");
  }
  return r.probability(key);
}

Circle circle(TomlReader& r) {
  Circle c{point(r, "centre"), length(r, "radius")};
  return c;
}

HalfPlane half_plane(TomlReader& r) {
  // The normal is a direction, of any finite length.
  const auto normal = r.fixed<2>("normal");
  for (const double v : normal)
    if (!std::isfinite(v)) r.fail("normal", "must be a finite vector");
  // Scaled first by the power of two of its largest component (exact, so an ordinary normal
  // gives the same bits as without it), so that a length whose square overflows (1e308) or
  // underflows (a denormal) still gives the unit vector.
  const double largest = std::max(std::abs(normal[0]), std::abs(normal[1]));
  if (!(largest > 0.0)) r.fail("normal", "must be a non-zero vector");
  const int exponent = std::ilogb(largest);
  HalfPlane h{point(r, "point"),
              Vec2(std::scalbn(normal[0], -exponent), std::scalbn(normal[1], -exponent))};
  h.normal.normalize();
  return h;
}

Shape shape(TomlReader& r) {
  const std::string kind = r.string("shape");
  if (kind == "circle") return circle(r);
  if (kind == "half-plane") return half_plane(r);
  if (kind == "polygon") {
    Polygon poly;
    const toml::node* n = r.node("points");
    if (n == nullptr || !n->is_array()) r.fail("points", "must be an array of [x, y] points");
    for (const auto& el : *n->as_array()) {
      const auto* pt = el.as_array();
      if (pt == nullptr || pt->size() != 2 || !(*pt)[0].is_number() || !(*pt)[1].is_number())
        r.fail("points", "must be an array of [x, y] points");
      const double x = (*pt)[0].value<double>().value(), y = (*pt)[1].value<double>().value();
      check_coordinate(r, "points", x);
      check_coordinate(r, "points", y);
      poly.vertices.emplace_back(x, y);
    }
    if (poly.vertices.size() < 3) r.fail("points", "a polygon needs at least 3 points");
    return poly;
  }
  r.fail("shape", "must be \"circle\", \"half-plane\" or \"polygon\", got \"" + kind + "\"");
}

// The arena's interior: the regular polygon inside the walls' inner faces.
struct Interior {
  std::vector<Vec2> normals;  // outward, one per wall
  std::vector<Vec2> vertices;
  double face = 0.0;          // distance of every inner face from the centre
  bool contains(const Vec2& p) const {
    for (const Vec2& n : normals)
      if (p.dot(n) >= face) return false;
    return true;
  }
};

Interior interior_of(const Mission& m) {
  Interior in;
  in.face = m.arena_apothem() - m.wall_thickness / 2.0;
  const double circum = in.face / std::cos(kPi / m.arena_sides);
  for (int k = 0; k < m.arena_sides; ++k) {
    in.normals.push_back(unit(k * 2.0 * kPi / m.arena_sides));
    in.vertices.push_back(circum * unit((k + 0.5) * 2.0 * kPi / m.arena_sides));
  }
  return in;
}

bool segments_cross(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const double d1 = cross(b - a, c - a), d2 = cross(b - a, d - a);
  const double d3 = cross(d - c, a - c), d4 = cross(d - c, b - c);
  return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0));
}

bool overlaps(const Interior& in, const Shape& shape) {
  if (const auto* c = std::get_if<Circle>(&shape)) {
    // Convex polygon and disc: apart iff some face separates them, or (near a corner) the
    // nearest vertex is farther than the radius while the centre lies outside.
    if (in.contains(c->centre)) return true;
    for (const Vec2& n : in.normals)
      if (c->centre.dot(n) - in.face >= c->radius) return false;
    for (std::size_t k = 0; k < in.vertices.size(); ++k) {
      const Vec2& a = in.vertices[k];
      const Vec2& b = in.vertices[(k + 1) % in.vertices.size()];
      if (segment_distance(c->centre, a, b) < c->radius) return true;
    }
    return false;
  }
  if (const auto* h = std::get_if<HalfPlane>(&shape)) {
    for (const Vec2& v : in.vertices)
      if ((v - h->point).dot(h->normal) > 0.0) return true;
    return false;
  }
  const auto& poly = std::get<Polygon>(shape);
  for (const Vec2& v : poly.vertices)
    if (in.contains(v)) return true;
  for (const Vec2& v : in.vertices)
    if (poly.contains(v)) return true;
  for (std::size_t i = 0; i < poly.vertices.size(); ++i) {
    const Vec2& a = poly.vertices[i];
    const Vec2& b = poly.vertices[(i + 1) % poly.vertices.size()];
    for (std::size_t k = 0; k < in.vertices.size(); ++k)
      if (segments_cross(a, b, in.vertices[k], in.vertices[(k + 1) % in.vertices.size()]))
        return true;
  }
  return false;
}

constexpr double kMaxLightIntensity = 1000.0;

}  // namespace

Mission load_mission(const std::string& path) {
  const toml::table root = parse_toml_file(path);
  TomlReader r(path, root);
  Mission m;
  m.source = path;
  m.name = r.string("name");

  {
    TomlReader a = r.table("arena");
    const long long sides = a.integer("sides");
    if (sides < 3 || sides > 1000) a.fail("sides", "must be an integer in [3, 1000]");
    m.arena_sides = static_cast<int>(sides);
    m.arena_side = length(a, "side");
    m.wall_thickness = length(a, "wall_thickness");
    m.wall_height = length(a, "wall_height");
    if (m.arena_apothem() > kMaxLength)
      a.fail("side", "makes the arena's apothem " + base::shortest(m.arena_apothem()) +
                         " m, more than 10^4 m");
    if (m.wall_thickness >= m.arena_apothem())
      a.fail("wall_thickness",
             "must be less than the arena's apothem (" + base::shortest(m.arena_apothem()) + " m)");
    a.finish();
    const double circum = m.arena_side / (2.0 * std::sin(kPi / m.arena_sides));
    // Flat sides face +x: vertices at half a sector off the x axis.
    for (int k = 0; k < m.arena_sides; ++k) {
      const double a0 = (k - 0.5) * 2.0 * kPi / m.arena_sides;
      const double a1 = (k + 0.5) * 2.0 * kPi / m.arena_sides;
      m.walls.push_back({circum * unit(a0), circum * unit(a1), m.wall_thickness / 2.0,
                         m.wall_height});
    }
  }
  for (TomlReader& w : r.tables("obstacles")) {
    Wall wall{point(w, "from"), point(w, "to"), length(w, "thickness") / 2.0, length(w, "height")};
    w.finish();
    m.walls.push_back(wall);
    m.has_obstacles = true;
  }
  {
    TomlReader f = r.table("floor");
    m.floor_grey = grey(f, "colour");
    const Interior in = interior_of(m);
    for (TomlReader& p : f.tables("patches")) {
      FloorPatch patch{shape(p), grey(p, "colour")};
      if (!overlaps(in, patch.shape)) p.fail("shape", "lies wholly outside the arena");
      p.finish();
      m.patches.push_back(std::move(patch));
    }
    f.finish();
  }
  for (TomlReader& l : r.tables("lights")) {
    const auto pos = l.fixed<3>("position");
    for (const double v : pos) check_coordinate(l, "position", v);
    Light light{Eigen::Vector3d(pos[0], pos[1], pos[2]), l.non_negative("intensity")};
    if (light.intensity > kMaxLightIntensity)
      l.fail("intensity", "must be at most 1000 (the reference's lights are 0 to 5)");
    l.finish();
    m.lights.push_back(light);
  }
  {
    TomlReader rb = r.table("robots");
    const long long count = rb.integer("count");
    if (count < 1 || count > 100000) rb.fail("count", "must be an integer in [1, 100000]");
    m.robot_count = static_cast<int>(count);
    TomlReader pl = rb.table("placement");
    const std::string kind = pl.string("shape");
    if (kind != "disc") pl.fail("shape", "must be \"disc\", got \"" + kind + "\"");
    m.placement_radius = length(pl, "radius");
    if (m.placement_radius > m.arena_apothem())
      pl.fail("radius",
              "must be at most the arena's apothem (" + base::shortest(m.arena_apothem()) + " m)");
    const long long tries = pl.integer("tries");
    if (tries < 1 || tries > 1000000000) pl.fail("tries", "must be an integer in [1, 1e9]");
    m.placement_tries = static_cast<int>(tries);
    pl.finish();
    rb.finish();
  }
  m.duration = r.positive("duration");
  {
    TomlReader o = r.table("objective");
    const std::string kind = o.string("kind");
    if (kind == "aggregation") {
      AggregationObjective agg;
      const Interior in = interior_of(m);
      for (TomlReader& s : o.tables("spots")) {
        agg.spots.push_back(circle(s));
        if (!overlaps(in, agg.spots.back())) s.fail("centre", "the spot lies wholly outside the arena");
        s.finish();
      }
      if (agg.spots.empty()) o.fail("spots", "aggregation needs at least one spot");
      m.objective = agg;
    } else if (kind == "foraging") {
      ForagingObjective fo;
      const Interior in = interior_of(m);
      for (TomlReader& s : o.tables("sources")) {
        fo.sources.push_back(circle(s));
        if (!overlaps(in, fo.sources.back()))
          s.fail("centre", "the source lies wholly outside the arena");
        s.finish();
      }
      if (fo.sources.empty()) o.fail("sources", "foraging needs at least one source");
      TomlReader n = o.table("nest");
      fo.nest = half_plane(n);
      if (!overlaps(in, fo.nest)) n.fail("point", "the nest lies wholly outside the arena");
      n.finish();
      m.objective = fo;
    } else {
      o.fail("kind", "must be \"aggregation\" or \"foraging\", got \"" + kind + "\"");
    }
    o.finish();
  }
  r.finish();
  return m;
}

}  // namespace automode::sim
