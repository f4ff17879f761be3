// The thesis' pose reasoning: which resting pose of the object would be graspable?
// Enumerates the stable resting poses of the completed object (faces of its convex
// hull — the fitted box's six faces — with the centre of mass above the face), with
// yaw samples; in each, samples antipodal grasps with the same sampler and gripper
// limits, keeps those the arm reaches without collision, and scores the pose. The
// best wins; near-ties go to the least rotation from the current pose, then to a
// pose next to a wall that can serve as a pivot. Every rejected pose says why.
// No DDS.
#pragma once
#include <string>
#include <vector>

#include "components/grasping/antipodal.hpp"
#include "planners/collision_world.hpp"
#include "planners/robot_model.hpp"
#include "planners/scene_facts.hpp"

namespace exg::pose_reasoner {

struct ReasonerParams {
  planners::BinInside bin = planners::default_scene().bin;
  int yaw_samples = 4;          // per resting face, over a half turn (boxes are symmetric)
  int grasps_checked = 12;      // best sampled grasps tried for reachability per pose
  double tie_margin = 0.1;      // scores within this fraction count as tied
  double wall_pivot_m = 0.03;   // a wall this close to the box can serve as a pivot
  grasping::AntipodalParams sampler;
};

struct CandidatePose {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // the box's pose at rest
  std::string face;              // which box face is down: "-z" (as now), "+x", ...
  double rotation_rad = 0;       // from the current pose
  double wall_distance_m = 0;    // from the box to the nearest wall
  int grasps = 0;                // reachable, collision-free grasps found
  double score = 0;
  std::string rejected;          // why it is not the goal; empty for the goal
  std::vector<grasping::Grasp6D> top_grasps;
};

struct GoalDecision {
  bool found = false;
  CandidatePose goal;
  std::vector<CandidatePose> candidates;  // every pose considered, the goal among them
};

// Antipodal contact pairs on a box of edge lengths `size`, in its own frame: they
// depend on the box alone, so they are found once and turned into grasps at each pose
// weighed (grasping::grasps_at).
grasping::AntipodalContacts box_contacts(const Eigen::Vector3d& size, const grasping::AntipodalParams& sampler);

// X_WB (the box in the world) and `box_size` are perception's fitted box (the completed object).
GoalDecision reason_goal(const Eigen::Isometry3d& X_WB, const Eigen::Vector3d& box_size,
                         planners::RobotModel& robot, planners::CollisionWorld& world,
                         const grasping::HandModel& hand, const ReasonerParams& params = {});

}  // namespace exg::pose_reasoner
