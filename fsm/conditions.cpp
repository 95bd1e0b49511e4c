// The six conditions (docs/modules.md): floor colours on the voted ground value g, neighbour counts
// through z(n), and a fixed probability. A condition draws only when it may fire.
#include "fsm/conditions.hpp"

#include <cmath>

#include "sim/robot_data.hpp"

namespace automode::fsm {

namespace {

enum class Floor { kBlack, kGray, kWhite };

class FloorCondition final : public Condition {
 public:
  FloorCondition(Floor floor, double beta) : floor_(floor), beta_(beta) {}
  bool test(const sim::RobotData& data, sim::Rng& rng) override {
    const double g = data.ground();
    const bool on = floor_ == Floor::kBlack  ? g <= 0.1
                    : floor_ == Floor::kGray ? (g > 0.1 && g < 0.95)
                                             : g >= 0.95;
    return on && rng.bernoulli(beta_);
  }
  Reads reads() const override { return {0, sim::kSenseGround}; }  // the ground vote

 private:
  Floor floor_;
  double beta_;
};

class NeighbourCondition final : public Condition {
 public:
  NeighbourCondition(double xi, double eta, bool inverted)
      : xi_(xi), eta_(eta), inverted_(inverted) {}
  bool test(const sim::RobotData& data, sim::Rng& rng) override {
    const double z = neighbour_probability(xi_, eta_, data.neighbours());
    return rng.bernoulli(inverted_ ? 1.0 - z : z);
  }
  Reads reads() const override { return {sim::kSenseMessages, 0}; }  // this step's senders

 private:
  double xi_, eta_;
  bool inverted_;
};

class FixedProbability final : public Condition {
 public:
  explicit FixedProbability(double beta) : beta_(beta) {}
  bool test(const sim::RobotData&, sim::Rng& rng) override { return rng.bernoulli(beta_); }
  Reads reads() const override { return {}; }

 private:
  double beta_;
};

}  // namespace

double neighbour_probability(double xi, double eta, int n) {
  return 1.0 / (1.0 + std::exp(eta * (xi - n)));
}

std::unique_ptr<Condition> make_black_floor(std::span<const double> p, const sim::Model&) {
  return std::make_unique<FloorCondition>(Floor::kBlack, p[0]);
}
std::unique_ptr<Condition> make_gray_floor(std::span<const double> p, const sim::Model&) {
  return std::make_unique<FloorCondition>(Floor::kGray, p[0]);
}
std::unique_ptr<Condition> make_white_floor(std::span<const double> p, const sim::Model&) {
  return std::make_unique<FloorCondition>(Floor::kWhite, p[0]);
}
std::unique_ptr<Condition> make_neighbour_count(std::span<const double> p, const sim::Model&) {
  return std::make_unique<NeighbourCondition>(p[0], p[1], false);
}
std::unique_ptr<Condition> make_inverted_neighbour_count(std::span<const double> p,
                                                         const sim::Model&) {
  return std::make_unique<NeighbourCondition>(p[0], p[1], true);
}
std::unique_ptr<Condition> make_fixed_probability(std::span<const double> p, const sim::Model&) {
  return std::make_unique<FixedProbability>(p[0]);
}

}  // namespace automode::fsm
