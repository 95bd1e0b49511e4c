#include "runner/probes.hpp"

#include <fmt/format.h>

#include <cmath>
#include <vector>

#include "fsm/machine.hpp"
#include "fsm/registry.hpp"
#include "sim/world.hpp"

namespace automode::runner {

namespace {

constexpr int kStates = 4;           // columns state0..state3 (the grammar's maximum)
constexpr double kTouching = 0.071;  // m, centre distance of a contact (2 radii + 1 mm)

std::string number(double v) { return std::isnan(v) ? "NA" : fmt::format("{:.9g}", v); }

int behaviour_id(std::string_view name) {
  for (const fsm::BehaviourInfo& b : fsm::behaviours())
    if (b.name == name) return b.id;
  return -1;
}

}  // namespace

const char* probe_header() {
  return "seed,step,state0,state1,state2,state3,on_spot_pos,on_spot_neg,stopped_n,"
         "stopped_speed,msgs_mean,attr_n,attr_len,attr_bearing_abs,contacts";
}

ProbedRun probe_run(const fsm::Spec& spec, const sim::Mission& mission, const sim::Model& model,
                    std::uint32_t seed) {
  sim::World world(mission, model, seed);
  world.set_sensing(sim::Sensing::kEager);  // every robot's messages are routed every step
  std::vector<const fsm::Machine*> machines(static_cast<std::size_t>(world.robot_count()));
  world.set_controllers([&](int robot, const sim::Model& m) {
    auto machine = std::make_unique<fsm::Machine>(spec, m);
    machines[static_cast<std::size_t>(robot)] = machine.get();
    return machine;
  });

  const auto* aggregation = std::get_if<sim::AggregationObjective>(&mission.objective);
  const int stop = behaviour_id("stop"), attraction = behaviour_id("attraction");
  const int n = world.robot_count();
  const double dt = model.control_step;
  auto behaviour_of = [&](int i) {
    return spec
        .states[static_cast<std::size_t>(machines[static_cast<std::size_t>(i)]->current_state())]
        .behaviour.id;
  };

  ProbedRun out;
  out.csv = std::string(probe_header()) + "\n";
  std::vector<sim::Pose> before = world.poses();
  std::vector<int> behaviour_before(static_cast<std::size_t>(n), -1);
  while (world.steps_done() < world.steps_total()) {
    world.tick();
    const std::vector<sim::Pose>& poses = world.poses();
    int states[kStates] = {0, 0, 0, 0};
    int on_pos = 0, on_neg = 0, stopped = 0, stopped_moving = 0, attr_n = 0, contacts = 0;
    double stopped_speed = 0.0, msgs = 0.0, attr_len = 0.0, attr_bearing = 0.0;
    for (int i = 0; i < n; ++i) {
      const auto u = static_cast<std::size_t>(i);
      const int state = machines[u]->current_state();
      if (state < kStates) ++states[state];
      const sim::Vec2 p(poses[u].x, poses[u].y);
      if (aggregation != nullptr) {
        for (const sim::Circle& spot : aggregation->spots) {
          if ((p - spot.centre).squaredNorm() < spot.radius * spot.radius)
            ++(spot.centre.x() > 0 ? on_pos : on_neg);
        }
      }
      const int behaviour = behaviour_of(i);
      if (behaviour == stop) {
        ++stopped;
        if (behaviour_before[u] == stop) {
          ++stopped_moving;
          stopped_speed += std::hypot(poses[u].x - before[u].x, poses[u].y - before[u].y) / dt;
        }
      }
      const std::vector<sim::RabMessage>& inbox = world.messages_of(i);
      msgs += static_cast<double>(inbox.size());
      if (behaviour == attraction && !inbox.empty()) {
        sim::Vec2 pull(0, 0);
        for (const sim::RabMessage& m : inbox) pull += sim::Vec2(m.ux, m.uy) / (1.0 + m.range);
        ++attr_n;
        attr_len += pull.norm();
        attr_bearing += std::abs(std::atan2(pull.y(), pull.x()));
      }
      for (int j = i + 1; j < n; ++j) {
        const auto v = static_cast<std::size_t>(j);
        if (std::hypot(poses[u].x - poses[v].x, poses[u].y - poses[v].y) < kTouching) ++contacts;
      }
      behaviour_before[u] = behaviour;
    }
    const double nan = std::nan("");
    out.csv +=
        fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", seed, world.steps_done(),
                    states[0], states[1], states[2], states[3], on_pos, on_neg, stopped,
                    number(stopped_moving > 0 ? stopped_speed / stopped_moving : nan),
                    number(msgs / n), attr_n, number(attr_n > 0 ? attr_len / attr_n : nan),
                    number(attr_n > 0 ? attr_bearing / attr_n : nan), contacts);
    before = poses;
  }
  out.score = world.score();
  return out;
}

}  // namespace automode::runner
