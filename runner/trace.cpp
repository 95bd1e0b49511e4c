#include "runner/trace.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <numbers>

#include "evostick/perceptron.hpp"
#include "fsm/dot.hpp"
#include "fsm/machine.hpp"
#include "fsm/registry.hpp"
#include "grammar/codec.hpp"
#include "sim/error.hpp"
#include "sim/world.hpp"

namespace automode::runner {

namespace {

using nlohmann::json;

std::int64_t quantise(double value, double quantum) {
  return static_cast<std::int64_t>(std::llround(value / quantum));
}
std::int64_t position(double metres) { return quantise(metres, kPositionQuantum); }

// A heading wrapped into (-pi, pi], in mrad.
std::int64_t angle(double radians) {
  double a = std::remainder(radians, 2.0 * std::numbers::pi);
  if (a <= -std::numbers::pi) a += 2.0 * std::numbers::pi;
  return quantise(a, kAngleQuantum);
}

json point(const sim::Vec2& p) { return json::array({position(p.x()), position(p.y())}); }
json circle(const sim::Circle& c) {
  return json::array({position(c.centre.x()), position(c.centre.y()), position(c.radius)});
}
json half_plane(const sim::HalfPlane& h) {
  return {{"point", point(h.point)}, {"normal", json::array({h.normal.x(), h.normal.y()})}};
}

json mission_json(const sim::Mission& mission, const sim::Model& model) {
  json m = {
      {"name", mission.name},
      {"source", mission.source},
      {"arena", {{"sides", mission.arena_sides}, {"apothem", position(mission.arena_apothem())}}},
      {"robot_radius", position(model.radius)}};
  json walls = json::array();
  for (const sim::Wall& w : mission.walls) {
    walls.push_back({position(w.a.x()), position(w.a.y()), position(w.b.x()), position(w.b.y()),
                     position(w.half_thickness)});
  }
  m["walls"] = walls;
  json patches = json::array();
  for (const sim::FloorPatch& patch : mission.patches) {
    json p = {{"grey", patch.grey}};
    if (const auto* c = std::get_if<sim::Circle>(&patch.shape)) {
      p["circle"] = circle(*c);
    } else if (const auto* h = std::get_if<sim::HalfPlane>(&patch.shape)) {
      p["half_plane"] = half_plane(*h);
    } else {
      json vertices = json::array();
      for (const sim::Vec2& v : std::get<sim::Polygon>(patch.shape).vertices)
        vertices.push_back(point(v));
      p["polygon"] = vertices;
    }
    patches.push_back(p);
  }
  m["floor"] = {{"grey", mission.floor_grey}, {"patches", patches}};
  json lights = json::array();
  for (const sim::Light& l : mission.lights) {
    lights.push_back({{"position", json::array({position(l.position.x()), position(l.position.y()),
                                                position(l.position.z())})},
                      {"intensity", l.intensity}});
  }
  m["lights"] = lights;
  if (const auto* a = std::get_if<sim::AggregationObjective>(&mission.objective)) {
    m["spots"] = json::array();
    for (const sim::Circle& s : a->spots) m["spots"].push_back(circle(s));
  } else {
    const auto& f = std::get<sim::ForagingObjective>(mission.objective);
    m["sources"] = json::array();
    for (const sim::Circle& s : f.sources) m["sources"].push_back(circle(s));
    m["nest"] = half_plane(f.nest);
  }
  return m;
}

json behaviours_json() {
  json out = json::array();
  for (const fsm::BehaviourInfo& b : fsm::behaviours()) {
    out.push_back({{"id", b.id}, {"name", b.name}, {"label", b.label}, {"colour", b.colour}});
  }
  return out;
}

json pfsm_json(const fsm::Spec& spec) {
  json states = json::array(), transitions = json::array();
  for (std::size_t i = 0; i < spec.states.size(); ++i) {
    states.push_back({{"behaviour", spec.states[i].behaviour.id},
                      {"label", fsm::state_label(spec, static_cast<int>(i))}});
    for (const fsm::Transition& t : spec.states[i].transitions) {
      transitions.push_back({{"from", i},
                             {"to", t.target},
                             {"condition", t.condition.id},
                             {"label", fsm::condition_label(t.condition)}});
    }
  }
  return {{"kind", "pfsm"},
          {"pfsm", grammar::format(spec)},
          {"states", states},
          {"transitions", transitions}};
}

// A set of robot ids as a hexadecimal bit mask (bit j = robot j, lowest digit last, no
// leading zeros, "" for the empty set).
std::string hex_mask(const std::vector<bool>& bits) {
  std::size_t top = bits.size();
  while (top > 0 && !bits[top - 1]) --top;
  std::string out;
  for (std::size_t digit = (top + 3) / 4; digit-- > 0;) {
    int v = 0;
    for (std::size_t b = 0; b < 4; ++b) {
      const std::size_t j = digit * 4 + b;
      if (j < bits.size() && bits[j]) v |= 1 << b;
    }
    out.push_back("0123456789abcdef"[v]);
  }
  return out;
}

// Records the frames of a run; `state_of(i)` is robot i's PFSM state (nullptr: EvoStick).
class Recorder {
 public:
  Recorder(sim::World& world, std::function<int(int)> state_of, bool foraging)
      : world_(world),
        n_(world.robot_count()),
        state_of_(std::move(state_of)),
        foraging_(foraging),
        last_(static_cast<std::size_t>(n_), {0, 0, 0}),
        last_received_(static_cast<std::size_t>(n_),
                       std::vector<bool>(static_cast<std::size_t>(n_), false)) {}

  void record_frame(bool initial) {
    const std::vector<sim::Pose>& poses = world_.poses();
    std::string states, carrying, received;
    for (int i = 0; i < n_; ++i) {
      const auto u = static_cast<std::size_t>(i);
      const std::int64_t q[3] = {position(poses[u].x), position(poses[u].y), angle(poses[u].theta)};
      for (int k = 0; k < 3; ++k) {
        coords_[k].push_back(initial ? q[k] : q[k] - last_[u][static_cast<std::size_t>(k)]);
        last_[u][static_cast<std::size_t>(k)] = q[k];
      }
      const sim::Wheels w = initial ? sim::Wheels{0.0, 0.0} : world_.wheels(i);
      left_.push_back(quantise(w.left, kWheelQuantum));
      right_.push_back(quantise(w.right, kWheelQuantum));
      if (state_of_) states.push_back(static_cast<char>('0' + (initial ? 0 : state_of_(i))));
      if (foraging_) carrying.push_back(!initial && world_.carrying(i) ? '1' : '0');
      std::vector<bool> now(static_cast<std::size_t>(n_), false);
      if (!initial) {
        for (const sim::RabMessage& m : world_.messages_of(i))
          now[static_cast<std::size_t>(m.sender)] = true;
      }
      std::vector<bool> changed(now.size());
      for (std::size_t j = 0; j < now.size(); ++j) changed[j] = now[j] != last_received_[u][j];
      if (i > 0) received.push_back(',');
      received += hex_mask(changed);
      last_received_[u] = std::move(now);
    }
    if (state_of_) states_.push_back(states);
    if (foraging_) carrying_.push_back(carrying);
    received_.push_back(received);
    score_.push_back(world_.score());
  }

  json frames() const {
    json f = {{"x", coords_[0]}, {"y", coords_[1]},       {"theta", coords_[2]}, {"left", left_},
              {"right", right_}, {"received", received_}, {"score", score_}};
    if (state_of_) f["state"] = states_;
    if (foraging_) f["carrying"] = carrying_;
    return f;
  }

 private:
  sim::World& world_;
  int n_;
  std::function<int(int)> state_of_;
  bool foraging_;
  std::vector<std::array<std::int64_t, 3>> last_;
  std::vector<std::vector<bool>> last_received_;
  std::vector<std::int64_t> coords_[3], left_, right_;
  std::vector<std::string> states_, carrying_, received_;
  std::vector<double> score_;
};

TracedRun record(sim::World& world, const sim::Mission& mission, const sim::Model& model,
                 std::uint32_t seed, json controller, std::function<int(int)> state_of) {
  const bool foraging = std::holds_alternative<sim::ForagingObjective>(mission.objective);
  Recorder recorder(world, std::move(state_of), foraging);
  recorder.record_frame(/*initial=*/true);
  while (world.steps_done() < world.steps_total()) {
    world.tick();
    recorder.record_frame(/*initial=*/false);
  }
  TracedRun out;
  out.score = world.score();
  out.trace = {
      {"format", "automode-trace"},
      {"version", 1},
      {"quanta",
       {{"position", kPositionQuantum}, {"angle", kAngleQuantum}, {"wheel", kWheelQuantum}}},
      {"seed", seed},
      {"control_step", model.control_step},
      {"steps", world.steps_total()},
      {"robots", world.robot_count()},
      {"score", out.score},
      {"mission", mission_json(mission, model)},
      {"behaviours", behaviours_json()},
      {"controller", std::move(controller)},
      {"frames", recorder.frames()}};
  return out;
}

}  // namespace

TracedRun trace_pfsm(const fsm::Spec& spec, const sim::Mission& mission, const sim::Model& model,
                     std::uint32_t seed) {
  sim::World world(mission, model, seed);
  world.set_sensing(sim::Sensing::kEager);  // every robot's messages routed every step
  std::vector<const fsm::Machine*> machines(static_cast<std::size_t>(world.robot_count()));
  world.set_controllers([&](int robot, const sim::Model& m) {
    auto machine = std::make_unique<fsm::Machine>(spec, m);
    machines[static_cast<std::size_t>(robot)] = machine.get();
    return machine;
  });
  return record(world, mission, model, seed, pfsm_json(spec),
                [&](int i) { return machines[static_cast<std::size_t>(i)]->current_state(); });
}

TracedRun trace_genome(const evostick::Genome& genome, const sim::Mission& mission,
                       const sim::Model& model, std::uint32_t seed) {
  sim::World world(mission, model, seed);
  world.set_sensing(sim::Sensing::kEager);
  world.set_controllers(evostick::perceptron_factory(genome));
  return record(world, mission, model, seed,
                {{"kind", "evostick"}, {"colour", fsm::kNoBehaviourColour}}, nullptr);
}

// --- decoding

namespace {

[[noreturn]] void fail(const std::string& what) { throw Error("trace: " + what); }

// `where` names the object ("" for the document itself).
const json& member(const json& object, const char* key, const std::string& where) {
  const std::string prefix = where.empty() ? "" : where + ": ";
  if (!object.is_object()) fail(fmt::format("{}expected an object", prefix));
  const auto it = object.find(key);
  if (it == object.end()) fail(fmt::format("{}missing key \"{}\"", prefix, key));
  return *it;
}

// A character for an error message: itself when printable, else its code ("\x0a").
std::string shown(char c) {
  const auto u = static_cast<unsigned char>(c);
  return u >= 0x20 && u < 0x7f ? std::string(1, c) : fmt::format("\\x{:02x}", u);
}

std::int64_t integer(const json& v, const std::string& where, std::int64_t lo, std::int64_t hi) {
  if (!v.is_number_integer()) fail(fmt::format("{}: expected an integer", where));
  if (v.is_number_unsigned() && v.get<std::uint64_t>() > static_cast<std::uint64_t>(hi))
    fail(fmt::format("{}: {} is outside [{}, {}]", where, v.get<std::uint64_t>(), lo, hi));
  const std::int64_t x = v.get<std::int64_t>();
  if (x < lo || x > hi) fail(fmt::format("{}: {} is outside [{}, {}]", where, x, lo, hi));
  return x;
}

const json& array_of(const json& frames, const char* key, std::size_t count) {
  const json& a = member(frames, key, "frames");
  if (!a.is_array() || a.size() != count) {
    fail(fmt::format("frames.{}: expected an array of {} entries, got {}", key, count,
                     a.is_array() ? fmt::format("{}", a.size()) : std::string(a.type_name())));
  }
  return a;
}

std::vector<int> mask_bits(std::string_view hex, int robots, const std::string& where) {
  std::vector<int> bits;
  for (std::size_t k = 0; k < hex.size(); ++k) {
    const char c = hex[hex.size() - 1 - k];
    int v;
    if (c >= '0' && c <= '9') {
      v = c - '0';
    } else if (c >= 'a' && c <= 'f') {
      v = c - 'a' + 10;
    } else {
      fail(fmt::format("{}: '{}' is not a lowercase hexadecimal digit", where, shown(c)));
    }
    for (int b = 0; b < 4; ++b) {
      if ((v >> b & 1) == 0) continue;
      const int j = static_cast<int>(k) * 4 + b;
      if (j >= robots) fail(fmt::format("{}: names robot {} of {}", where, j, robots));
      bits.push_back(j);
    }
  }
  return bits;
}

// What the viewer reads besides the frames: the quanta (ours), the arena, the robots' size,
// the behaviours.
void check_drawing_keys(const json& trace) {
  const json& quanta = member(trace, "quanta", "");
  const std::pair<const char*, double> ours[] = {
      {"position", kPositionQuantum}, {"angle", kAngleQuantum}, {"wheel", kWheelQuantum}};
  for (const auto& [key, value] : ours) {
    const json& q = member(quanta, key, "quanta");
    if (!q.is_number() || q.get<double>() != value)
      fail(fmt::format("quanta.{}: expected {} (version 1's quantum)", key, value));
  }
  const json& mission = member(trace, "mission", "");
  const json& arena = member(mission, "arena", "mission");
  integer(member(arena, "sides", "mission.arena"), "mission.arena.sides", 3, 1000);
  integer(member(arena, "apothem", "mission.arena"), "mission.arena.apothem", 1, 1LL << 40);
  integer(member(mission, "robot_radius", "mission"), "mission.robot_radius", 1, 1LL << 40);
  for (const char* key : {"walls", "lights"}) {
    if (!member(mission, key, "mission").is_array())
      fail(fmt::format("mission.{}: expected an array", key));
  }
  if (!member(member(mission, "floor", "mission"), "patches", "mission.floor").is_array())
    fail("mission.floor.patches: expected an array");
  const json& behaviours = member(trace, "behaviours", "");
  if (!behaviours.is_array() || behaviours.size() != fsm::behaviours().size())
    fail(fmt::format("behaviours: expected an array of {}", fsm::behaviours().size()));
}

// A PFSM's states and transitions; returns the number of states.
int check_pfsm(const json& controller) {
  const json& states = member(controller, "states", "controller");
  if (!states.is_array() || states.empty() || states.size() > 10)
    fail("controller.states: expected an array of 1 to 10 states");
  const auto n = static_cast<std::int64_t>(states.size());
  const auto last_behaviour = static_cast<std::int64_t>(fsm::behaviours().size()) - 1;
  for (std::size_t i = 0; i < states.size(); ++i) {
    const std::string where = fmt::format("controller.states[{}]", i);
    integer(member(states[i], "behaviour", where), where + ".behaviour", 0, last_behaviour);
    if (!member(states[i], "label", where).is_string()) fail(where + ".label: expected a string");
  }
  const json& transitions = member(controller, "transitions", "controller");
  if (!transitions.is_array()) fail("controller.transitions: expected an array");
  for (std::size_t k = 0; k < transitions.size(); ++k) {
    const std::string where = fmt::format("controller.transitions[{}]", k);
    integer(member(transitions[k], "from", where), where + ".from", 0, n - 1);
    integer(member(transitions[k], "to", where), where + ".to", 0, n - 1);
    if (!member(transitions[k], "label", where).is_string())
      fail(where + ".label: expected a string");
  }
  return static_cast<int>(n);
}

}  // namespace

DecodedTrace decode_trace(const json& trace) {
  if (!trace.is_object()) fail("expected a JSON object");
  const json& format = member(trace, "format", "");
  if (format != "automode-trace") fail("format: expected \"automode-trace\"");
  if (integer(member(trace, "version", ""), "version", 0, 1000) != 1)
    fail("version: this automode reads version 1");
  DecodedTrace out;
  out.steps = static_cast<int>(integer(member(trace, "steps", ""), "steps", 0, 100000000));
  out.robots = static_cast<int>(integer(member(trace, "robots", ""), "robots", 1, 100000));
  if (!member(trace, "score", "").is_number()) fail("score: expected a number");
  // The viewer's clock: the seconds of one step (a model's control_step, > 0).
  const json& step = member(trace, "control_step", "");
  if (!step.is_number() || !(step.get<double>() > 0.0) || !std::isfinite(step.get<double>()))
    fail("control_step: expected a positive number of seconds");
  if (!member(trace, "mission", "").is_object()) fail("mission: expected an object");
  const json& controller = member(trace, "controller", "");
  const json& kind = member(controller, "kind", "controller");
  if (kind != "pfsm" && kind != "evostick") fail("controller.kind: expected pfsm or evostick");
  check_drawing_keys(trace);
  int n_states = 0;
  if (kind == "pfsm") n_states = check_pfsm(controller);
  const json& frames = member(trace, "frames", "");
  const std::size_t n_frames = static_cast<std::size_t>(out.steps) + 1;
  const std::size_t robots = static_cast<std::size_t>(out.robots);
  const std::size_t cells = n_frames * robots;
  const json& xs = array_of(frames, "x", cells);
  const json& ys = array_of(frames, "y", cells);
  const json& thetas = array_of(frames, "theta", cells);
  const json& lefts = array_of(frames, "left", cells);
  const json& rights = array_of(frames, "right", cells);
  const json& received = array_of(frames, "received", n_frames);
  const json& score = array_of(frames, "score", n_frames);
  const json* states = kind == "pfsm" ? &array_of(frames, "state", n_frames) : nullptr;
  const json* carrying =
      frames.contains("carrying") ? &array_of(frames, "carrying", n_frames) : nullptr;
  constexpr std::int64_t kBig = 1LL << 40;
  std::vector<std::array<std::int64_t, 3>> sum(robots, {0, 0, 0});
  // Each robot's set of senders, sorted (sparse: a swarm of many robots hears few of them).
  std::vector<std::vector<int>> heard(robots);
  for (std::size_t t = 0; t < n_frames; ++t) {
    std::vector<sim::Pose> poses(robots);
    std::vector<sim::Wheels> wheels(robots);
    for (std::size_t i = 0; i < robots; ++i) {
      const std::size_t k = t * robots + i;
      const std::string where = fmt::format("frames[{}] robot {}", t, i);
      const json* coordinates[3] = {&xs[k], &ys[k], &thetas[k]};
      const char* names[3] = {" x", " y", " theta"};
      for (std::size_t c = 0; c < 3; ++c) {
        sum[i][c] += integer(*coordinates[c], where + names[c], -kBig, kBig);
        if (sum[i][c] < -kBig || sum[i][c] > kBig)
          fail(fmt::format("{}{}: the sum of the deltas leaves [{}, {}]", where, names[c], -kBig,
                           kBig));
      }
      poses[i] = {static_cast<double>(sum[i][0]) * kPositionQuantum,
                  static_cast<double>(sum[i][1]) * kPositionQuantum,
                  static_cast<double>(sum[i][2]) * kAngleQuantum};
      wheels[i] = {
          static_cast<double>(integer(lefts[k], where + " left", -kBig, kBig)) * kWheelQuantum,
          static_cast<double>(integer(rights[k], where + " right", -kBig, kBig)) * kWheelQuantum};
    }
    out.poses.push_back(std::move(poses));
    out.wheels.push_back(std::move(wheels));
    auto chars = [&](const json& a, const char* key) {
      if (!a[t].is_string() || a[t].get_ref<const std::string&>().size() != robots)
        fail(fmt::format("frames.{}[{}]: expected a string of {} characters", key, t, robots));
      return a[t].get<std::string>();
    };
    if (states != nullptr) {
      const std::string s = chars(*states, "state");
      std::vector<int> row;
      for (char c : s) {
        if (c < '0' || c >= '0' + n_states)
          fail(fmt::format("frames.state[{}]: '{}' is not a state of the PFSM", t, shown(c)));
        row.push_back(c - '0');
      }
      out.states.push_back(std::move(row));
    }
    if (carrying != nullptr) {
      const std::string s = chars(*carrying, "carrying");
      std::vector<bool> row;
      for (char c : s) {
        if (c != '0' && c != '1')
          fail(fmt::format("frames.carrying[{}]: '{}' is not 0 or 1", t, shown(c)));
        row.push_back(c == '1');
      }
      out.carrying.push_back(std::move(row));
    }
    if (!received[t].is_string()) fail(fmt::format("frames.received[{}]: expected a string", t));
    const std::string& line = received[t].get_ref<const std::string&>();
    std::vector<std::string_view> fields;
    for (std::size_t start = 0;;) {
      const std::size_t end = line.find(',', start);
      fields.push_back(std::string_view(line).substr(start, end - start));
      if (end == std::string::npos) break;
      start = end + 1;
    }
    if (fields.size() != robots) {
      fail(fmt::format("frames.received[{}]: expected {} comma-separated fields, got {}", t, robots,
                       fields.size()));
    }
    std::vector<std::vector<int>> row(robots);
    for (std::size_t i = 0; i < robots; ++i) {
      const std::string where = fmt::format("frames.received[{}] robot {}", t, i);
      for (int j : mask_bits(fields[i], out.robots, where)) {
        auto at = std::lower_bound(heard[i].begin(), heard[i].end(), j);
        if (at != heard[i].end() && *at == j) {
          heard[i].erase(at);  // XOR: a sender that was heard is no longer
        } else {
          heard[i].insert(at, j);
        }
      }
      row[i] = heard[i];
    }
    out.received.push_back(std::move(row));
    if (!score[t].is_number()) fail(fmt::format("frames.score[{}]: expected a number", t));
    out.score.push_back(score[t].get<double>());
  }
  return out;
}

json parse_trace(const std::string& text, const std::string& what) {
  json trace = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (trace.is_discarded()) throw Error(fmt::format("{}: not a JSON document", what));
  try {
    decode_trace(trace);
  } catch (const Error& e) {
    throw Error(fmt::format("{}: {}", what, e.what()));
  }
  return trace;
}

}  // namespace automode::runner
