#include "planners/collision_world.hpp"

#include "planners/scene_statics.hpp"

#include <map>
#include <stdexcept>

#include <fcl/fcl.h>
#include <mujoco/mujoco.h>
#include <octomap/octomap.h>

namespace exg::planners {

namespace {

using Shape = std::shared_ptr<fcl::CollisionGeometryd>;

// An FCL shape for a MuJoCo geom, grown by `pad`.
Shape shape_of(int type, const double* size, double pad) {
  switch (type) {
    case mjGEOM_BOX: return std::make_shared<fcl::Boxd>(2 * (size[0] + pad), 2 * (size[1] + pad), 2 * (size[2] + pad));
    case mjGEOM_CAPSULE: return std::make_shared<fcl::Capsuled>(size[0] + pad, 2 * size[1]);
    case mjGEOM_CYLINDER: return std::make_shared<fcl::Cylinderd>(size[0] + pad, 2 * (size[1] + pad));
    case mjGEOM_SPHERE: return std::make_shared<fcl::Sphered>(size[0] + pad);
    default: return nullptr;  // planes and meshes are not used for planning
  }
}

struct Obstacle {
  std::string name;
  std::unique_ptr<fcl::CollisionObjectd> object;
};

// fcl::collide goes straight to the shapes' narrow phase; two objects whose bounding
// boxes (computed when each was placed) are apart cannot touch, and most pairs a check
// asks about are (a finger and the far wall), so those are answered without it.
bool collide(const fcl::CollisionObjectd& a, const fcl::CollisionObjectd& b) {
  if (!a.getAABB().overlap(b.getAABB())) return false;
  const fcl::CollisionRequestd request;
  fcl::CollisionResultd result;
  return fcl::collide(&a, &b, request, result) > 0;
}

}  // namespace

struct CollisionWorld::Impl {
  double padding = 0;
  std::vector<Obstacle> statics;
  std::unique_ptr<fcl::CollisionObjectd> object;
  // Robot shapes by geom id, made on first use for a given RobotModel's geoms.
  mutable std::map<int, std::unique_ptr<fcl::CollisionObjectd>> robot;
};

CollisionWorld::CollisionWorld(const std::string& scene_xml, double padding_m) : impl_(std::make_unique<Impl>()) {
  impl_->padding = padding_m;
  for (const auto& g : load_scene_statics(scene_xml)) {
    auto shape = shape_of(g.type, g.size, 0.0);
    if (!shape) continue;
    fcl::Transform3d T = fcl::Transform3d::Identity();
    T.translation() = g.pose.translation();
    T.linear() = g.pose.linear();
    impl_->statics.push_back({g.name, std::make_unique<fcl::CollisionObjectd>(shape, T)});
  }
}

CollisionWorld::~CollisionWorld() = default;

void CollisionWorld::set_object(const ObjectBox& box) {
  auto shape = std::make_shared<fcl::Boxd>(box.size.x(), box.size.y(), box.size.z());
  fcl::Transform3d T = fcl::Transform3d::Identity();
  T.linear() = box.pose.linear();
  T.translation() = box.pose.translation();
  impl_->object = std::make_unique<fcl::CollisionObjectd>(shape, T);
}

void CollisionWorld::set_object_cloud(const std::vector<float>& xyz, double resolution_m) {
  auto tree = std::make_shared<octomap::OcTree>(resolution_m);
  for (std::size_t i = 0; i + 2 < xyz.size(); i += 3) tree->updateNode(octomap::point3d(xyz[i], xyz[i + 1], xyz[i + 2]), true);
  tree->updateInnerOccupancy();
  impl_->object = std::make_unique<fcl::CollisionObjectd>(std::make_shared<fcl::OcTreed>(tree));
}

void CollisionWorld::clear_object() { impl_->object.reset(); }
bool CollisionWorld::has_object() const { return impl_->object != nullptr; }

std::vector<std::string> CollisionWorld::obstacle_names() const {
  std::vector<std::string> out;
  for (const auto& o : impl_->statics) out.push_back(o.name);
  return out;
}

CollisionCheck CollisionWorld::check(const RobotModel& robot, Allowed allowed) const {
  for (const CollisionGeom& g : robot.collision_geoms()) {
    auto& obj = impl_->robot[g.geom];
    if (!obj) {
      auto shape = shape_of(g.type, g.size, impl_->padding);
      if (!shape) continue;
      obj = std::make_unique<fcl::CollisionObjectd>(shape);
    }
    const Eigen::Isometry3d P = robot.geom_pose(g.geom);
    fcl::Transform3d T = fcl::Transform3d::Identity();
    T.linear() = P.linear();
    T.translation() = P.translation();
    obj->setTransform(T);
    obj->computeAABB();
    for (const auto& s : impl_->statics)
      if (collide(*obj, *s.object)) return {true, g.name + " / " + s.name};
    if (impl_->object && allowed != Allowed::object_ignored && !(g.fingertip && allowed == Allowed::fingertips_on_object) &&
        collide(*obj, *impl_->object))
      return {true, g.name + " / object"};
  }
  return {};
}

CollisionCheck CollisionWorld::check_shapes(const std::vector<PlacedShape>& shapes, bool with_object) const {
  for (const PlacedShape& p : shapes) {
    auto shape = shape_of(p.type, p.size, impl_->padding);
    if (!shape) continue;
    fcl::Transform3d T = fcl::Transform3d::Identity();
    T.linear() = p.pose.linear();
    T.translation() = p.pose.translation();
    const fcl::CollisionObjectd obj(shape, T);  // its bounding box computed here
    for (const auto& s : impl_->statics)
      if (collide(obj, *s.object)) return {true, p.name + " / " + s.name};
    if (with_object && impl_->object && collide(obj, *impl_->object)) return {true, p.name + " / object"};
  }
  return {};
}

}  // namespace exg::planners
