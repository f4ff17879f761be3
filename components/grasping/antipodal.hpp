// The 6-DoF antipodal grasp sampler (GPD-style): sample contact pairs along the
// surface normals within the friction cone, build the hand pose around them, check
// the hand model against table, bin and the object with FCL, score and sort.
// No DDS.
#pragma once
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "planners/collision_world.hpp"
#include "planners/robot_model.hpp"
#include "planners/scene_facts.hpp"

namespace exg::grasping {

// The hand's collision shapes relative to the TCP, at a given finger opening,
// taken from models/panda.xml through the planners' robot model.
class HandModel {
 public:
  explicit HandModel(planners::RobotModel& robot);
  // Shapes of the hand with its TCP at X_WT (in the world) and fingers `width` apart.
  std::vector<planners::PlacedShape> at(const Eigen::Isometry3d& X_WT, double width) const;
  // The last arm link's shapes (link7, the flange the hand is bolted to) with the TCP at
  // X_WT: rigid with the hand, and what a box tipped up tall against the fingers meets.
  std::vector<planners::PlacedShape> wrist_at(const Eigen::Isometry3d& X_WT) const;

 private:
  // The shapes of the bodies `keep` picks, posed in the TCP's frame with the fingers
  // `width` apart.
  std::vector<planners::PlacedShape> relative_to_tcp(double width, const std::function<bool(int body)>& keep) const;

  planners::RobotModel& robot_;
  // The shapes relative to the TCP by finger width, for the last few widths asked for:
  // the sampler asks for the same width at every approach around a contact pair, and a
  // box's pairs have one of its three sizes (the grasp check of reposer_mpc's
  // rollouts asks for them in score order, so one width alone was posed again and again).
  static constexpr std::size_t kCachedWidths = 8;
  mutable std::map<double, std::vector<planners::PlacedShape>> relative_;
};

// The robot, the static scene and the hand, from models/ (one source of truth), as
// the grasp sampler and the pose reasoner need them.
struct GraspModels {
  explicit GraspModels(const planners::GripperFacts& gripper = planners::default_gripper(),
                       const std::string& scene_xml = planners::kSceneFile);
  planners::RobotModel robot;
  planners::CollisionWorld world;
  HandModel hand;  // refers to `robot`
};

struct AntipodalParams {
  planners::GripperFacts gripper = planners::default_gripper();  // contacts meet the pads' middle
  double friction = 0.5;
  int samples = 300;                      // first contacts drawn
  int approaches = 8;                     // approach directions tried around each closing axis
  double ray_radius_m = 0.004;            // how close to the closing line a second contact must be
  double min_up_approach = -0.2;          // cos of approach vs straight down; below: not tried
  // Score lost per metre of gravity's lever about the closing line (the points' centroid
  // beside it): a grasp far from the centre of mass lets the lifted object swing about
  // the fingers and slip out.
  double off_centre_per_m = 3.0;
  int max_grasps = 0;  // stop after this many collision-free grasps, best first (0: all)
  uint64_t seed = 1;
};

struct Grasp6D {
  Eigen::Isometry3d tcp = Eigen::Isometry3d::Identity();  // z: approach, y: closing axis
  double width = 0;          // between the contacts
  double antipodality = 0;   // min cosine of the contact normals to the closing line
  double approach = 0;       // cos of the approach to straight down
  double off_centre = 0;     // m, gravity's lever about the closing line
  double score = 0;
};

// Antipodal contact pairs on an object's points, in the points' frame: what depends on
// the object's shape alone. Grasps at a pose of the object come from grasps_at, so a
// caller weighing many poses of one object (pose_reasoner) finds the pairs once.
struct ContactPair {
  Eigen::Vector3d first, second;  // the fingers' contacts
  Eigen::Vector3d ortho;          // a unit vector across the closing line: approaches turn about it
  double antipodality = 0;        // min cosine of the contact normals to the closing line
};
struct AntipodalContacts {
  std::vector<ContactPair> pairs;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  // of the points
};
AntipodalContacts antipodal_contacts(const std::vector<float>& xyz, const std::vector<float>& normals,
                                     const AntipodalParams& params = {});

// Grasps on the contact pairs with the object at `object_pose` (world from the pairs'
// frame); the hand is checked against `world` (static scene, and its object if it has
// one), best first, until params.max_grasps are found.
std::vector<Grasp6D> grasps_at(const AntipodalContacts& contacts, const Eigen::Isometry3d& object_pose,
                               const HandModel& hand, const planners::CollisionWorld& world,
                               const AntipodalParams& params = {});

// Both at once, for points in the world frame. Best first.
std::vector<Grasp6D> sample_antipodal_grasps(const std::vector<float>& xyz, const std::vector<float>& normals,
                                             const HandModel& hand, const planners::CollisionWorld& world,
                                             const AntipodalParams& params = {});

}  // namespace exg::grasping
