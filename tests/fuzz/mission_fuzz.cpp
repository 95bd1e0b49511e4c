// Mission files (docs/missions.md) through sim::load_mission, which reads only from a path:
// the bytes go to a file in a per-process scratch folder. A mission that loads must satisfy
// the rules docs/missions.md states (finite coordinates, a placement disc within the arena's
// apothem, lengths and coordinates within 10^4 m, at least one robot, a positive duration).
// automode::Error is the expected rejection.
#include <cmath>
#include <string>
#include <variant>

#include "sim/error.hpp"
#include "sim/mission.hpp"
#include "tests/fuzz/fuzz_support.hpp"

namespace {

bool finite(const automode::sim::Vec2& p) { return std::isfinite(p.x()) && std::isfinite(p.y()); }

bool finite(const automode::sim::Shape& shape) {
  using namespace automode::sim;
  if (const auto* c = std::get_if<Circle>(&shape)) {
    return finite(c->centre) && std::isfinite(c->radius);
  }
  if (const auto* h = std::get_if<HalfPlane>(&shape)) return finite(h->point) && finite(h->normal);
  for (const Vec2& v : std::get<Polygon>(shape).vertices) {
    if (!finite(v)) return false;
  }
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace automode;
  static const std::string path = fuzz::scratch_dir() + "/mission.toml";
  fuzz::write_file(path, fuzz::text_of(data, size));
  sim::Mission m;
  try {
    m = sim::load_mission(path);
  } catch (const Error&) {
    return 0;
  }
  const double apothem = m.arena_apothem();
  fuzz::require(std::isfinite(apothem) && apothem > 0.0 && apothem <= 1e4, "mission",
                "arena apothem not in (0, 10^4 m]");
  fuzz::require(apothem - m.wall_thickness / 2.0 > 0.0, "mission", "the walls leave no interior");
  for (const sim::Wall& w : m.walls) {
    fuzz::require(w.a.allFinite() && w.b.allFinite() && w.a.cwiseAbs().maxCoeff() <= 2e4 &&
                      w.b.cwiseAbs().maxCoeff() <= 2e4,
                  "mission", "a wall beyond 2 x 10^4 m");
  }
  fuzz::require(m.robot_count >= 1, "mission", "a mission without robots was accepted");
  fuzz::require(std::isfinite(m.duration) && m.duration > 0.0, "mission", "duration not > 0");
  fuzz::require(m.placement_radius >= 0.0 && m.placement_radius <= apothem, "mission",
                "a placement disc beyond the arena's apothem was accepted");
  fuzz::require(m.placement_tries >= 1, "mission", "placement tries not >= 1");
  for (const sim::FloorPatch& p : m.patches) {
    fuzz::require(finite(p.shape), "mission", "a patch with a non-finite coordinate");
  }
  for (const sim::Light& l : m.lights) {
    fuzz::require(l.position.allFinite() && std::isfinite(l.intensity), "mission",
                  "a light with a non-finite value");
  }
  if (const auto* a = std::get_if<sim::AggregationObjective>(&m.objective)) {
    for (const sim::Circle& c : a->spots) {
      fuzz::require(finite(sim::Shape{c}), "mission", "a spot with a non-finite coordinate");
    }
  }
  // The floor is read everywhere a robot may stand.
  fuzz::require(std::isfinite(m.floor_at(sim::Vec2(0.0, 0.0))), "mission", "floor_at(0, 0)");
  return 0;
}
