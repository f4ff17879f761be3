// Episode `seed` rendered by the sim's three depth cameras and seen through
// perception, with the pose reasoner's goal for it: what the executive hands a
// reposer, without DDS. For tests and benchmarks of re-posing.
#pragma once
#include <algorithm>
#include <cstdint>

#include "components/grasping/antipodal.hpp"
#include "components/perception/perception.hpp"
#include "components/pose_reasoner/pose_reasoner.hpp"
#include "components/reposing/reposer.hpp"
#include "components/sim/cameras.hpp"
#include "components/sim/cloud.hpp"
#include "components/sim/world.hpp"

namespace exg::testing {

struct Observed {
  perception::ObjectEstimate object;
  pose_reasoner::GoalDecision goal;
};

// `models` are the robot, scene and hand the pose reasoner checks its goal with.
inline Observed observe_episode(uint64_t seed, grasping::GraspModels& models) {
  sim::World world(EXG_SOURCE_DIR "/models/scene.xml");
  sim::DepthCameras cams(world.model(), 640, 480);
  world.reset(sim::sample_episode(seed));
  Observed o;
  o.object = perception::estimate_object(sim::fuse_cloud(cams.render(world.data()), {}).xyz);
  o.goal = pose_reasoner::reason_goal(o.object.box_pose, o.object.box_size, models.robot, models.world, models.hand);
  return o;
}

// What the executive would ask a reposer about it: perception's box and surface, the
// pose reasoner's goal, the arm at home, pushes at the executive's 0.08 m/s from 5 cm.
inline reposing::ReposeProblem repose_problem(const Observed& o, uint64_t rng_seed) {
  reposing::ReposeProblem p;
  p.X_WB = o.object.box_pose;
  p.box_size = o.object.box_size;
  p.surface = o.object.completed;
  p.surface_normals = o.object.completed_normals;
  p.floor_z = o.object.floor_z;
  p.X_WG = o.goal.goal.pose;
  std::copy(sim::kHomeJoints.begin(), sim::kHomeJoints.end(), p.joints.begin());
  p.push_speed_mps = 0.08;
  p.push_standoff_m = 0.05;
  p.rng_seed = rng_seed;
  return p;
}

}  // namespace exg::testing
