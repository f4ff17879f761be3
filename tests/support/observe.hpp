// Episode `seed` rendered by the sim's three depth cameras and seen through
// perception, with the pose reasoner's goal for it: what the executive hands a
// reposer, without DDS. For tests and benchmarks of re-posing.
#pragma once
#include <cstdint>

#include "components/grasping/antipodal.hpp"
#include "components/perception/perception.hpp"
#include "components/pose_reasoner/pose_reasoner.hpp"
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

}  // namespace exg::testing
