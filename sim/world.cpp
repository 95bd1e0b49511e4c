// The tick and the state it works on; each device lives in its own file (neighbours,
// range_and_bearing, ground, light, proximity, objective, placement).
#include "sim/world.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "base/numbers.hpp"
#include "sim/error.hpp"
#include "sim/fast_math.hpp"
#include "sim/placement.hpp"

namespace automode::sim {

namespace {

using Clock = std::chrono::steady_clock;

// Accumulates the time of a scope into `slot` when profiling is on.
class Section {
 public:
  Section(bool on, std::chrono::nanoseconds& slot) : on_(on), slot_(slot) {
    if (on_) start_ = Clock::now();
  }
  ~Section() {
    if (on_) slot_ += Clock::now() - start_;
  }

 private:
  bool on_;
  std::chrono::nanoseconds& slot_;
  Clock::time_point start_;
};

double half_extent(const Mission& mission, const Model& model) {
  double extent = 0.0;
  for (const Wall& w : mission.walls) extent = std::max({extent, w.a.norm(), w.b.norm()});
  return extent + model.radius;
}

}  // namespace

World::World(const Mission& mission, const Model& model, std::uint32_t seed, Noise noise)
    : mission_(mission),
      model_(model),
      noise_(noise),
      sensor_noise_(seed),
      perturbed_(switches_of(model.perturbation)),
      arena_(mission),
      rab_(mission, model, perturbed_, noise.rab_loss),
      ground_(mission, model),
      light_(mission, model, arena_),
      proximity_(model, arena_, perturbed_.proximity_map),
      objective_(mission, mission.robot_count) {
  const int n = mission.robot_count;
  // A run has at least one step and at most 10^8 (a 100 ms step: 115 days).
  const double steps = std::round(mission.duration / model.control_step);
  if (!(steps >= 1.0 && steps <= 1e8)) {
    throw Error(mission.source + ": duration: " + base::shortest(mission.duration) +
                " s at the model's control step of " + base::shortest(model.control_step) +
                " s makes " + (steps >= 1.0 ? "more than 10^8" : "no") +
                " control steps; a run needs 1 to 10^8");
  }
  steps_total_ = static_cast<int>(steps);
  wheels_.assign(static_cast<std::size_t>(n), Wheels{});
  cos_.assign(static_cast<std::size_t>(n), 1.0);
  sin_.assign(static_cast<std::size_t>(n), 0.0);
  needs_.assign(static_cast<std::size_t>(n), kSenseAll);
  inbox_.resize(static_cast<std::size_t>(n));
  for (auto& box : inbox_) box.reserve(16);
  robot_rng_.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) robot_rng_.push_back(Rng::for_stream(seed, StreamKind::kRobot, i));

  // Fixed perturbations: each robot from its own stream, so they never shift another
  // stream's draws (and the reference model draws none).
  perturbations_.assign(static_cast<std::size_t>(n), Perturbation{});
  if (perturbed_.any()) {
    for (int i = 0; i < n; ++i) {
      Rng rng = Rng::for_stream(seed, StreamKind::kPerturbation, i);
      perturbations_[static_cast<std::size_t>(i)] = draw_perturbation(model.perturbation, rng);
    }
  }
  wheels_perturbed_ = perturbed_.wheel_map || perturbed_.wheel_gain;

  // Robots within range-and-bearing range can hear, shadow or touch one another.
  const double close_reach = model.prox_ring_radius + model.prox_range + model.radius;
  const double reach = std::max(model.rab_range, close_reach) + 2.0 * model.radius;
  neighbours_.configure(half_extent(mission, model), reach, close_reach, n);

  Rng placement = Rng::for_stream(seed, StreamKind::kPlacement);
  poses_ = place_robots(mission, model, placement);
  physics_ = make_physics(mission, model, n);
  physics_->reset(poses_);
  moved();
}

World::~World() = default;

void World::set_poses(const std::vector<Pose>& poses) {
  if (poses.size() != poses_.size())
    throw std::invalid_argument("World::set_poses: " + std::to_string(poses.size()) +
                                " poses for " + std::to_string(poses_.size()) + " robots");
  poses_ = poses;
  physics_->reset(poses_);
  moved();
}

void World::set_controllers(const ControllerFactory& factory) {
  controllers_.clear();
  for (int i = 0; i < robot_count(); ++i) {
    controllers_.push_back(factory(i, model_));
    controllers_.back()->reset(robot_rng_[static_cast<std::size_t>(i)]);
  }
}

void World::command(int i, Wheels w) {
  if (wheels_perturbed_) {
    const Perturbation& pt = perturbations_[static_cast<std::size_t>(i)];
    if (perturbed_.wheel_map) {
      w.left = distort(w.left, pt.wheel_map[0], model_.max_wheel_speed);
      w.right = distort(w.right, pt.wheel_map[1], model_.max_wheel_speed);
    }
    if (perturbed_.wheel_gain) {
      w.left *= pt.wheel_gain[0];
      w.right *= pt.wheel_gain[1];
    }
  }
  if (noise_.wheels && model_.wheel_noise > 0.0) {
    Rng& rng = robot_rng_[static_cast<std::size_t>(i)];
    w.left *= 1.0 + rng.normal(0.0, model_.wheel_noise);
    w.right *= 1.0 + rng.normal(0.0, model_.wheel_noise);
  }
  wheels_[static_cast<std::size_t>(i)] = w;
}

void World::physics_step() {
  {
    Section s(profiling_, profile_.physics);
    physics_->step(wheels_, poses_);
  }
  Section s(profiling_, profile_.neighbours);
  moved();
}

void World::moved(bool with_near) {
  for (std::size_t i = 0; i < poses_.size(); ++i) {
    const SinCos h = sin_cos(poses_[i].theta);
    cos_[i] = h.cos;
    sin_[i] = h.sin;
  }
  neighbours_.refresh(poses_, with_near);
}

void World::route(int i) {
  Section s(profiling_, profile_.messages);
  if (!neighbours_.has_near()) neighbours_.refresh(poses_, true);
  const auto k = static_cast<std::size_t>(i);
  rab_.route(poses_[k], cos_[k], sin_[k], neighbours_.near(i), perturbations_[k],
             sensor_noise_.stream(i, NoiseDevice::kRabLoss, step_),
             sensor_noise_.stream(i, NoiseDevice::kRabPacket, step_), inbox_[k]);
  ++counts_.messages;
}

void World::route_messages() {
  for (int i = 0; i < robot_count(); ++i) route(i);
}

void World::sense(int i, Readings& out, SensorMask mask) {
  const auto k = static_cast<std::size_t>(i);
  const Pose& pi = poses_[k];
  const Perturbation& pt = perturbations_[k];
  const Vec2 p(pi.x, pi.y);
  const double c = cos_[k], sn = sin_[k];
  // Each device's noise is its own counter-based stream: the order does not matter.
  if (mask & kSenseGround) {
    Section s(profiling_, profile_.ground);
    const NoiseStream noise = sensor_noise_.stream(i, NoiseDevice::kGround, step_);
    ground_.read(p, c, sn, noise_.ground && model_.ground_noise > 0.0 ? &noise : nullptr, pt,
                 out.ground);
    ++counts_.ground;
  }
  if (mask & kSenseLight) {
    Section s(profiling_, profile_.light);
    const NoiseStream noise = sensor_noise_.stream(i, NoiseDevice::kLight, step_);
    // Without near lists the light tests every robot's shadow from the poses.
    const bool near = neighbours_.has_near();
    light_.read(i, poses_, near ? neighbours_.near(i) : std::span<const Neighbour>{},
                near ? neighbours_.reach() : 0.0,
                noise_.light && model_.light_noise > 0.0 ? &noise : nullptr, pt, out.light);
    ++counts_.light;
  }
  if (mask & kSenseProximity) {
    Section s(profiling_, profile_.proximity);
    const NoiseStream noise = sensor_noise_.stream(i, NoiseDevice::kProximity, step_);
    proximity_.read(p, c, sn, neighbours_.close(i),
                    noise_.proximity && model_.prox_noise > 0.0 ? &noise : nullptr, pt,
                    out.proximity);
    ++counts_.proximity;
  }
  if (mask & kSenseMessages) route(i);
  out.messages = inbox_[k];
  out.sensed = mask;
}

double World::score() const { return objective_.score(poses_); }

void World::tick() {
  // What each controller reads this tick is known before physics: the near lists are built
  // only when some robot routes messages.
  SensorMask any = 0;
  for (std::size_t i = 0; i < poses_.size(); ++i) {
    needs_[i] = sensing_ == Sensing::kEager ? kSenseAll : controllers_[i]->needs();
    any |= needs_[i];
  }
  {
    Section s(profiling_, profile_.physics);
    physics_->step(wheels_, poses_);
  }
  {
    Section s(profiling_, profile_.neighbours);
    moved((any & kSenseMessages) != 0);
  }
  Readings readings;
  for (int i = 0; i < robot_count(); ++i) {
    sense(i, readings, needs_[static_cast<std::size_t>(i)]);
    Wheels w;
    {
      Section s(profiling_, profile_.controllers);
      w = controllers_[static_cast<std::size_t>(i)]->step(readings,
                                                         robot_rng_[static_cast<std::size_t>(i)]);
    }
    Section s(profiling_, profile_.wheels);
    command(i, w);
  }
  {
    Section s(profiling_, profile_.other);
    objective_.update(poses_);
  }
  ++step_;
}

void World::run_to_end() {
  while (step_ < steps_total_) tick();
}

RunResult run(const Mission& mission, const Model& model, const ControllerFactory& factory,
              std::uint32_t seed, const RunOptions& options) {
  World world(mission, model, seed, options.noise);
  world.enable_profile(options.profile);
  world.set_sensing(options.sensing);
  world.set_controllers(factory);
  RunResult result;
  if (options.trace) {
    result.trace.reserve(static_cast<std::size_t>(world.steps_total()) + 1);
    result.trace.push_back(world.poses());
  }
  while (world.steps_done() < world.steps_total()) {
    world.tick();
    if (options.trace) result.trace.push_back(world.poses());
  }
  result.score = world.score();
  result.profile = world.profile();
  result.device_counts = world.device_counts();
  return result;
}

}  // namespace automode::sim
