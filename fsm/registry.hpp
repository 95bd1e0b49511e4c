#pragma once
// The module registry: one table of behaviours and one of conditions, the single source
// for the parser's checks, the DOT labels and the generated irace parameter file. Adding
// a module is one new file (its class and factory) plus one row in registry.cpp.
#include <memory>
#include <span>
#include <string_view>
#include <vector>

#include "sim/readings.hpp"
#include "sim/rng.hpp"

namespace automode::sim {
struct Model;
class RobotData;
}

namespace automode::fsm {

enum class ParamType { kInteger, kReal };

// The sensors a module reads (sim::SensorMask bits): `now` on the steps it runs, `window`
// through a window of past steps (the ground vote, the message buffer), which a PFSM must
// then sense on every step.
struct Reads {
  sim::SensorMask now = 0;
  sim::SensorMask window = 0;
};

struct ParamInfo {
  std::string_view key;         // switch stem: "rwm" gives --rwm<I>, "p" gives --p<I>x<J>
  std::string_view irace_name;  // irace parameter stem: "RWM" gives RWM<I>, "B" gives B<I>x<J>
  std::string_view symbol;      // for labels: "tau", "alpha", "beta", "xi", "eta"
  ParamType type;
  double lo, hi;                // inclusive range
};

// A behaviour instance belongs to one robot's machine; it may keep state between steps.
class Behaviour {
 public:
  virtual ~Behaviour() = default;
  // Called when its state is entered.
  virtual void reset() {}
  // Wheel speeds (m/s) for this step.
  virtual sim::Wheels step(const sim::RobotData& data, sim::Rng& rng) = 0;
  virtual Reads reads() const = 0;
};

class Condition {
 public:
  virtual ~Condition() = default;
  // Whether the transition fires this step; draws from `rng` only when it may fire.
  virtual bool test(const sim::RobotData& data, sim::Rng& rng) = 0;
  virtual Reads reads() const = 0;
};

struct BehaviourInfo {
  int id;
  std::string_view name;   // "exploration"
  std::string_view label;  // DOT label stem: "Exploration"
  // The behaviour's colour in the viewer, the SVG drawings and the README's key
  // (docs/trace.md, "Colours"): "#rrggbb".
  std::string_view colour;
  std::vector<ParamInfo> params;
  std::unique_ptr<Behaviour> (*make)(std::span<const double> params, const sim::Model& model);
};

struct ConditionInfo {
  int id;
  std::string_view name;
  std::string_view label;
  std::vector<ParamInfo> params;
  std::unique_ptr<Condition> (*make)(std::span<const double> params, const sim::Model& model);
};

// The colour of robots that run no PFSM (EvoStick) in the viewer.
inline constexpr std::string_view kNoBehaviourColour = "#555555";

// Indexed by id (ids are 0..size-1).
const std::vector<BehaviourInfo>& behaviours();
const std::vector<ConditionInfo>& conditions();

}  // namespace automode::fsm
