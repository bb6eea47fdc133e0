#include "engine/planning/collision_checker.h"

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/broadphase/default_broadphase_callbacks.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>

#include <algorithm>
#include <cmath>

namespace pomeseg::planning {
namespace {

using CollisionObject = fcl::CollisionObjectd;

std::shared_ptr<fcl::CollisionGeometryd> geometryOf(const robot::CollisionShape& s, double padding) {
  switch (s.kind) {
    case robot::CollisionShape::Kind::Sphere:
      return std::make_shared<fcl::Sphered>(s.radius + padding);
    case robot::CollisionShape::Kind::Capsule:
      return std::make_shared<fcl::Capsuled>(s.radius + padding, s.length);
    case robot::CollisionShape::Kind::Box:
      return std::make_shared<fcl::Boxd>(s.size.x() + 2 * padding, s.size.y() + 2 * padding, s.size.z() + 2 * padding);
  }
  return nullptr;
}

const char* linkName(int link) {
  static const char* names[] = {"base",     "right_l0", "right_l1", "right_l2",  "right_l3",
                                "right_l4", "right_l5", "right_l6", "right_hand"};
  return link >= 0 && link < kBodyLinks ? names[link] : "?";
}

}  // namespace

struct CollisionChecker::Environment {
  std::vector<std::unique_ptr<CollisionObject>> objects;
  fcl::DynamicAABBTreeCollisionManagerd manager;
};

struct CollisionChecker::RobotObjects {
  std::vector<std::unique_ptr<CollisionObject>> objects;  ///< parallel to body.shapes()
};

CollisionChecker::CollisionChecker(std::shared_ptr<const RobotBody> body, const PlanningScene& scene, double padding)
    : body_(std::move(body)), robot_(std::make_unique<RobotObjects>()), padding_(padding) {
  auto env = std::make_shared<Environment>();
  const auto add = [&](std::shared_ptr<fcl::CollisionGeometryd> g, const Eigen::Isometry3d& pose) {
    env->objects.push_back(std::make_unique<CollisionObject>(std::move(g), pose.linear(), pose.translation()));
  };
  // The floor: a thick slab under floorZ.
  Eigen::Isometry3d floor = Eigen::Isometry3d::Identity();
  floor.translation() = Eigen::Vector3d(0, 0, scene.floorZ - 0.5);
  add(std::make_shared<fcl::Boxd>(20.0, 20.0, 1.0), floor);
  for (const auto& o : scene.obstacles) {
    switch (o.kind) {
      case Obstacle::Kind::Box:
        add(std::make_shared<fcl::Boxd>(o.size.x(), o.size.y(), o.size.z()), o.pose);
        break;
      case Obstacle::Kind::Sphere: {
        Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
        p.translation() = o.a;
        add(std::make_shared<fcl::Sphered>(o.radius), p);
        break;
      }
      case Obstacle::Kind::Capsule: {
        const Eigen::Vector3d axis = o.b - o.a;
        Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
        p.translation() = 0.5 * (o.a + o.b);
        if (axis.norm() > 1e-12) {
          p.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis).toRotationMatrix();
        }
        add(std::make_shared<fcl::Capsuled>(o.radius, axis.norm()), p);
        break;
      }
    }
  }
  const auto voxel = std::make_shared<fcl::Boxd>(scene.canopyVoxel, scene.canopyVoxel, scene.canopyVoxel);
  for (const auto& v : scene.canopy) {
    Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
    p.translation() = v.cast<double>();
    add(voxel, p);
  }
  std::vector<CollisionObject*> raw;
  raw.reserve(env->objects.size());
  for (auto& o : env->objects) {
    o->computeAABB();
    raw.push_back(o.get());
  }
  env->manager.registerObjects(raw);
  env->manager.setup();
  environment_ = env;
  for (const auto& s : body_->shapes()) {
    robot_->objects.push_back(std::make_unique<CollisionObject>(geometryOf(s.shape, padding_)));
  }
}

CollisionChecker::~CollisionChecker() = default;

CollisionChecker::CollisionChecker(const CollisionChecker& other)
    : body_(other.body_),
      environment_(other.environment_),
      robot_(std::make_unique<RobotObjects>()),
      padding_(other.padding_) {
  for (const auto& s : body_->shapes()) {
    robot_->objects.push_back(std::make_unique<CollisionObject>(geometryOf(s.shape, padding_)));
  }
}

std::size_t CollisionChecker::environmentObjects() const {
  return environment_->objects.size();
}

bool CollisionChecker::inCollision(const robot::JointVector& q) const {
  return check(q).collision;
}

CollisionReport CollisionChecker::check(const robot::JointVector& q) const {
  const auto poses = body_->linkPoses(q);
  const auto& shapes = body_->shapes();
  for (std::size_t i = 0; i < shapes.size(); ++i) {
    Eigen::Isometry3d pose = poses[static_cast<std::size_t>(shapes[i].link)];
    pose.translate(shapes[i].shape.centre);
    robot_->objects[i]->setTransform(pose.linear(), pose.translation());
    robot_->objects[i]->computeAABB();
  }
  // Against the environment (the base's own shapes stand on the floor by design: skip them).
  for (std::size_t i = 0; i < shapes.size(); ++i) {
    if (shapes[i].link == 0) {
      continue;
    }
    fcl::DefaultCollisionData<double> data;
    environment_->manager.collide(robot_->objects[i].get(), &data, fcl::DefaultCollisionFunction<double>);
    if (data.result.isCollision()) {
      return {true, std::string(linkName(shapes[i].link)) + " with the environment"};
    }
  }
  // Self-collision between links that may not touch.
  const fcl::CollisionRequestd request;
  for (std::size_t i = 0; i < shapes.size(); ++i) {
    for (std::size_t j = i + 1; j < shapes.size(); ++j) {
      if (body_->allowedContact(shapes[i].link, shapes[j].link)) {
        continue;
      }
      fcl::CollisionResultd result;
      if (fcl::collide(robot_->objects[i].get(), robot_->objects[j].get(), request, result) > 0) {
        return {true, std::string(linkName(shapes[i].link)) + " with " + linkName(shapes[j].link)};
      }
    }
  }
  return {};
}

CollisionReport CollisionChecker::checkSegment(const robot::JointVector& a, const robot::JointVector& b,
                                               double resolution) const {
  const double span = (b - a).cwiseAbs().maxCoeff();
  const int steps = std::max(1, static_cast<int>(std::ceil(span / std::max(resolution, 1e-6))));
  for (int k = 0; k <= steps; ++k) {
    const robot::JointVector q = a + (b - a) * (static_cast<double>(k) / steps);
    if (const auto v = body_->model().limitViolation(q)) {
      return {true, *v};
    }
    if (auto r = check(q); r.collision) {
      return r;
    }
  }
  return {};
}

CollisionReport CollisionChecker::checkPath(const std::vector<robot::JointVector>& path, double resolution) const {
  if (path.empty()) {
    return {true, "empty path"};
  }
  for (std::size_t i = 0; i < path.size(); ++i) {
    if (!path[i].allFinite()) {
      return {true, "waypoint " + std::to_string(i) + " is not finite"};
    }
  }
  if (path.size() == 1) {
    return checkSegment(path[0], path[0], resolution);
  }
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    if (auto r = checkSegment(path[i], path[i + 1], resolution); r.collision) {
      r.what += " (segment " + std::to_string(i) + ")";
      return r;
    }
  }
  return {};
}

}  // namespace pomeseg::planning
