// What the robot may not hit: the static scene (table, bin) read from
// models/scene.xml, and the object — as a box (perception's fitted box) or as an
// octree of the observed cloud. FCL does the geometry. No DDS.
#pragma once
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "planners/robot_model.hpp"

namespace exg::planners {

struct ObjectBox {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  // full edge lengths
};

// Which contacts are allowed in a check.
enum class Allowed {
  nothing,                 // free-space motion: the robot touches nothing
  fingertips_on_object,    // pushing or grasping: finger pads may touch the object, nothing else may
  object_ignored,          // lifting a held object: the object moves with the hand
};

// A shape placed in the world, for checking things that are not the arm (a hand
// alone, at a candidate grasp).
struct PlacedShape {
  std::string name;
  int type = 0;        // mjtGeom
  double size[3]{};    // MuJoCo's geom size
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  bool fingertip = false;  // a finger pad
};

struct CollisionCheck {
  bool collides = false;
  std::string what;  // the first colliding pair, e.g. "link5_col / bin_wall_px"
};

class CollisionWorld {
 public:
  // Every geom of `scene_xml` that is not part of the robot (bodies under "link0")
  // and not the free box becomes a static obstacle. `padding_m` inflates the robot.
  // @throws std::runtime_error when the scene cannot be loaded.
  explicit CollisionWorld(const std::string& scene_xml, double padding_m = 0.005);
  ~CollisionWorld();
  CollisionWorld(const CollisionWorld&) = delete;
  CollisionWorld& operator=(const CollisionWorld&) = delete;

  void set_object(const ObjectBox& box);
  // The object as the occupied cells of an octree of `xyz` (x0 y0 z0 x1 ...).
  void set_object_cloud(const std::vector<float>& xyz, double resolution_m = 0.01);
  void clear_object();
  bool has_object() const;

  // Checks `robot` in its current configuration (RobotModel::set).
  CollisionCheck check(const RobotModel& robot, Allowed allowed) const;
  // Checks free shapes against the static scene and, if `with_object`, the object.
  CollisionCheck check_shapes(const std::vector<PlacedShape>& shapes, bool with_object) const;
  std::vector<std::string> obstacle_names() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace exg::planners
