// The Bullet engine: a btDiscreteDynamicsWorld with the robots as dynamic cylinders held
// in the plane (linear factor (1,1,0), angular factor (0,0,1), no gravity), the walls as
// static boxes, and the differential drive as a velocity target reached through forces
// capped at Model::max_force / max_torque, over Model::bullet_substeps substeps per tick.
// A fresh world is built per run (per Physics object), so runs never share state.
#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "sim/mission.hpp"
#include "sim/model.hpp"
#include "sim/physics.hpp"

namespace automode::sim {

namespace {

class BulletPhysics final : public Physics {
 public:
  BulletPhysics(const Mission& mission, const Model& model, int robots) : model_(model) {
    dispatcher_ = std::make_unique<btCollisionDispatcher>(&config_);
    world_ = std::make_unique<btDiscreteDynamicsWorld>(dispatcher_.get(), &broadphase_,
                                                       &solver_, &config_);
    world_->setGravity(btVector3(0, 0, 0));
    world_->getSolverInfo().m_restitutionVelocityThreshold =
        static_cast<btScalar>(model.bullet_restitution_threshold);

    // Bullet combines two bodies' coefficients by product. A robot-robot value c is set
    // per body, without a global contact callback: robots get sqrt(c), walls
    // body² / sqrt(c), so robot-robot contacts get c and robot-wall ones keep body², up to
    // rounding (the model loader rejects c = 0 with a non-zero body value).
    robot_friction_ = model.friction;
    wall_friction_ = model.friction;
    if (model.bullet_robot_friction) {
      robot_friction_ = std::sqrt(*model.bullet_robot_friction);
      wall_friction_ =
          robot_friction_ > 0.0 ? model.friction * model.friction / robot_friction_ : 0.0;
    }
    robot_restitution_ = model.restitution;
    wall_restitution_ = model.restitution;
    if (model.bullet_robot_restitution) {
      robot_restitution_ = std::sqrt(*model.bullet_robot_restitution);
      wall_restitution_ = robot_restitution_ > 0.0
                              ? model.restitution * model.restitution / robot_restitution_
                              : 0.0;
    }

    for (const Wall& w : mission.walls) {
      const Vec2 mid = 0.5 * (w.a + w.b);
      const Vec2 ab = w.b - w.a;
      auto shape = std::make_unique<btBoxShape>(
          btVector3(0.5 * ab.norm(), w.half_thickness, 0.5 * w.height));
      shape->setMargin(model.bullet_margin);
      btTransform t;
      t.setIdentity();
      t.setOrigin(btVector3(mid.x(), mid.y(), 0.5 * w.height));
      t.setRotation(btQuaternion(btVector3(0, 0, 1), std::atan2(ab.y(), ab.x())));
      add_body(std::move(shape), 0.0, t, wall_friction_, wall_restitution_);
    }

    robot_shape_ = std::make_unique<btCylinderShapeZ>(
        btVector3(model.radius, model.radius, 0.5 * model.height));
    robot_shape_->setMargin(model.bullet_margin);
    for (int i = 0; i < robots; ++i) {
      btTransform t;
      t.setIdentity();
      t.setOrigin(btVector3(0, 0, 0.5 * model.height));
      btRigidBody* body = add_body(nullptr, model.mass, t, robot_friction_, robot_restitution_);
      body->setLinearFactor(btVector3(1, 1, 0));
      body->setAngularFactor(btVector3(0, 0, 1));
      body->setActivationState(DISABLE_DEACTIVATION);
      robots_.push_back(body);
    }
    heading0_.assign(static_cast<std::size_t>(robots), 0.0);
  }

  ~BulletPhysics() override {
    for (auto& b : bodies_) world_->removeRigidBody(b.get());
  }

  void reset(std::span<const Pose> poses) override {
    for (std::size_t i = 0; i < poses.size(); ++i) {
      btRigidBody* b = robots_[i];
      btTransform t;
      t.setIdentity();
      t.setOrigin(btVector3(poses[i].x, poses[i].y, 0.5 * model_.height));
      t.setRotation(btQuaternion(btVector3(0, 0, 1), poses[i].theta));
      b->setWorldTransform(t);
      b->getMotionState()->setWorldTransform(t);
      b->setLinearVelocity(btVector3(0, 0, 0));
      b->setAngularVelocity(btVector3(0, 0, 0));
      b->clearForces();
    }
    actual_.assign(robots_.size(), Wheels{});
  }

  void step(std::span<const Wheels> wheels, std::span<Pose> poses) override {
    const int substeps = model_.bullet_substeps;
    const double dt = model_.control_step / substeps;
    const double inertia = robots_.empty() ? 1.0 : 1.0 / robots_[0]->getInvInertiaTensorWorld()[2][2];
    for (std::size_t i = 0; i < robots_.size(); ++i) heading0_[i] = poses[i].theta;
    const bool lag = model_.motor_lag > 0.0;
    const double follow = lag ? std::min(1.0, dt / model_.motor_lag) : 1.0;
    for (int s = 0; s < substeps; ++s) {
      for (std::size_t i = 0; i < robots_.size(); ++i) {
        btRigidBody* b = robots_[i];
        const Wheels* ws = &wheels[i];
        if (lag) {  // first-order motor lag, per substep
          actual_[i].left += (wheels[i].left - actual_[i].left) * follow;
          actual_[i].right += (wheels[i].right - actual_[i].right) * follow;
          ws = &actual_[i];
        }
        const double v = 0.5 * (ws->left + ws->right);
        const double w = (ws->right - ws->left) / model_.wheel_separation;
        // Linear target along the heading at the start of the tick, as dynamics2d.
        const btVector3 target(v * std::cos(heading0_[i]), v * std::sin(heading0_[i]), 0);
        btVector3 force = (target - b->getLinearVelocity()) * (model_.mass / dt);
        const double f = force.length();
        if (f > model_.max_force) force *= model_.max_force / f;
        double torque = (w - b->getAngularVelocity().z()) * inertia / dt;
        torque = std::clamp(torque, -model_.max_torque, model_.max_torque);
        b->applyCentralForce(force);
        b->applyTorque(btVector3(0, 0, torque));
      }
      world_->stepSimulation(dt, 0, dt);
      for (btRigidBody* b : robots_) b->clearForces();
    }
    for (std::size_t i = 0; i < robots_.size(); ++i) {
      const btTransform& t = robots_[i]->getWorldTransform();
      poses[i].x = t.getOrigin().x();
      poses[i].y = t.getOrigin().y();
      btScalar yaw, pitch, roll;
      t.getBasis().getEulerZYX(yaw, pitch, roll);
      poses[i].theta = yaw;
    }
  }

 private:
  btRigidBody* add_body(std::unique_ptr<btCollisionShape> own_shape, double mass,
                        const btTransform& t, double friction, double restitution) {
    btCollisionShape* shape = own_shape ? own_shape.get() : robot_shape_.get();
    btVector3 inertia(0, 0, 0);
    if (mass > 0.0) shape->calculateLocalInertia(mass, inertia);
    auto motion = std::make_unique<btDefaultMotionState>(t);
    btRigidBody::btRigidBodyConstructionInfo info(mass, motion.get(), shape, inertia);
    info.m_friction = static_cast<btScalar>(friction);
    info.m_restitution = static_cast<btScalar>(restitution);
    auto body = std::make_unique<btRigidBody>(info);
    world_->addRigidBody(body.get());
    btRigidBody* raw = body.get();
    if (own_shape) shapes_.push_back(std::move(own_shape));
    motions_.push_back(std::move(motion));
    bodies_.push_back(std::move(body));
    return raw;
  }

  const Model& model_;
  double robot_friction_ = 0.0, wall_friction_ = 0.0;
  double robot_restitution_ = 0.0, wall_restitution_ = 0.0;
  btDefaultCollisionConfiguration config_;
  std::unique_ptr<btCollisionDispatcher> dispatcher_;
  btDbvtBroadphase broadphase_;
  btSequentialImpulseConstraintSolver solver_;
  std::unique_ptr<btDiscreteDynamicsWorld> world_;
  std::unique_ptr<btCollisionShape> robot_shape_;
  std::vector<std::unique_ptr<btCollisionShape>> shapes_;
  std::vector<std::unique_ptr<btMotionState>> motions_;
  std::vector<std::unique_ptr<btRigidBody>> bodies_;
  std::vector<btRigidBody*> robots_;
  std::vector<double> heading0_;
  std::vector<Wheels> actual_;  // wheel speeds under motor lag (Model::motor_lag > 0)
};

}  // namespace

std::unique_ptr<Physics> make_bullet_physics(const Mission& mission, const Model& model,
                                             int robots) {
  return std::make_unique<BulletPhysics>(mission, model, robots);
}

}  // namespace automode::sim
