#include "fsm/machine.hpp"

#include <array>
#include <utility>

namespace automode::fsm {

Machine::Machine(const Spec& spec, const sim::Model& model) : data_(model) {
  for (const State& s : spec.states) {
    Node node;
    node.behaviour = behaviours()[static_cast<std::size_t>(s.behaviour.id)].make(s.behaviour.params,
                                                                                 model);
    for (const Transition& t : s.transitions) {
      node.edges.push_back(
          {t.target, conditions()[static_cast<std::size_t>(t.condition.id)].make(t.condition.params,
                                                                                 model)});
    }
    nodes_.push_back(std::move(node));
  }
  sim::SensorMask windowed = 0;
  for (const Node& node : nodes_) {
    Reads r = node.behaviour->reads();
    for (const Edge& e : node.edges) {
      const Reads c = e.condition->reads();
      r.now |= c.now;
      r.window |= c.window;
    }
    windowed |= r.window;
    needs_.push_back(r.now);
  }
  for (sim::SensorMask& m : needs_) m |= windowed;
}

void Machine::reset(sim::Rng&) {
  data_.reset();
  current_ = 0;
  entering_ = true;
}

sim::Wheels Machine::step(const sim::Readings& readings, sim::Rng& rng) {
  data_.update(readings);
  Node& node = nodes_[static_cast<std::size_t>(current_)];
  if (entering_) node.behaviour->reset();
  const sim::Wheels wheels = node.behaviour->step(data_, rng);
  if (entering_) {
    entering_ = false;
    return wheels;
  }
  const std::size_t n = node.edges.size();
  if (n == 0) return wheels;
  // Fisher-Yates over the edge indices (at most a handful: no allocation).
  std::array<std::uint8_t, 32> order{};
  std::vector<std::uint8_t> big;
  std::uint8_t* idx = order.data();
  if (n > order.size()) {
    big.resize(n);
    idx = big.data();
  }
  for (std::size_t k = 0; k < n; ++k) idx[k] = static_cast<std::uint8_t>(k);
  for (std::size_t k = n - 1; k > 0; --k) {
    const auto j = rng.uniform_int(static_cast<std::uint32_t>(k + 1));
    std::swap(idx[k], idx[j]);
  }
  for (std::size_t k = 0; k < n; ++k) {
    Edge& e = node.edges[idx[k]];
    if (e.condition->test(data_, rng)) {
      current_ = e.target;
      entering_ = true;
      break;
    }
  }
  return wheels;
}

sim::ControllerFactory machine_factory(const Spec& spec) {
  return [spec](int, const sim::Model& model) { return std::make_unique<Machine>(spec, model); };
}

}  // namespace automode::fsm
