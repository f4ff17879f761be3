// One source for each fact: the scene's from models/scene.xml, the gripper's from
// bringup/params/gripper.yaml and models/panda.xml. A gripper file with a wider
// stroke is followed by every part that uses the stroke: the sim, the planners,
// grasp detection, pose reasoning, training and the executive.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "components/executive/episode_machine.hpp"
#include "components/grasping/antipodal.hpp"
#include "components/grasping/planar.hpp"
#include "components/pose_reasoner/pose_reasoner.hpp"
#include "components/reposer_learned/train_env.hpp"
#include "components/sim/commands.hpp"
#include "components/sim/world.hpp"
#include "planners/gripper_facts.hpp"
#include "planners/primitives.hpp"
#include "planners/scene_facts.hpp"
#include "tests/support/box_points.hpp"
#include "tests/support/fake_episode_system.hpp"

namespace exg {
namespace {

using planners::GripperFacts;

// A copy of the shipped gripper file with another stroke, removed when done.
class WideGripper : public ::testing::Test {
 protected:
  static constexpr double kStroke = 0.12;
  void SetUp() override {
    path_ = std::filesystem::temp_directory_path() / ("exg_gripper_" + std::to_string(getpid()) + ".yaml");
    std::ofstream(path_) << "stroke_m: " << kStroke << "\ngrip_force_N: 40\npad_friction: 1.5\n";
    wide = planners::load_gripper_facts(path_.string());
  }
  void TearDown() override { std::filesystem::remove(path_); }

  std::filesystem::path path_;
  GripperFacts wide{};
  const GripperFacts& shipped = planners::default_gripper();
};

TEST(Facts, TheShippedGripperAndBinAreTheModelFiles) {
  const GripperFacts& g = planners::default_gripper();
  EXPECT_EQ(g.stroke_m, 0.08);
  EXPECT_EQ(g.grip_force_N, 40);
  EXPECT_EQ(g.pad_friction, 1.5);
  // models/panda.xml: left_pad size="0.01 0.008 0.027", 18 mm short of the TCP.
  EXPECT_EQ(g.pad_width_m, 0.02);
  EXPECT_EQ(g.pad_thickness_m, 0.016);
  EXPECT_EQ(g.pad_length_m, 0.054);
  EXPECT_EQ(g.pad_centre_above_tcp_m, 0.018);
  // models/scene.xml: the bin at x = 0.5, 0.45 x 0.54 m outside, 1 cm walls and floor.
  const planners::BinInside& b = planners::default_scene().bin;
  EXPECT_EQ(b.center_x, 0.5);
  EXPECT_EQ(b.center_y, 0.0);
  EXPECT_EQ(b.half_x, 0.215);
  EXPECT_EQ(b.half_y, 0.26);
  EXPECT_EQ(b.floor_z, 0.01);
  EXPECT_EQ(b.wall_top_z, 0.107);
  // A pushing hand's fingertips (9 mm below the TCP) 6 mm above the floor.
  EXPECT_EQ(planners::lowest_push_tcp_z(), 0.025);
}

TEST(Facts, ABadGripperFileSaysWhichKeyAndWhichFile) {
  const auto path = std::filesystem::temp_directory_path() / ("exg_bad_gripper_" + std::to_string(getpid()) + ".yaml");
  std::ofstream(path) << "stroke_m: -0.08\ngrip_force_N: 40\n";
  try {
    planners::load_gripper_facts(path.string());
    ADD_FAILURE() << "a negative stroke was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path.string() + ": stroke_m must be a positive number"), std::string::npos)
        << e.what();
  }
  std::ofstream(path) << "stroke_m: 0.08\ngrip_force_N: 40\n";
  EXPECT_THROW(planners::load_gripper_facts(path.string()), std::runtime_error) << "pad_friction is missing";
  std::filesystem::remove(path);
  EXPECT_THROW(planners::load_gripper_facts(path.string()), std::runtime_error) << "no file";
  EXPECT_THROW(sim::World(planners::kSceneFile, GripperFacts{}), std::invalid_argument) << "all-zero facts";
}

TEST_F(WideGripper, TheSimOpensToTheNewStroke) {
  sim::World narrow(planners::kSceneFile, shipped), w(planners::kSceneFile, wide);
  EXPECT_NE(run_gripper(narrow, 0.11, 10, {}).abort_reason, "");
  EXPECT_EQ(run_gripper(w, 0.11, 10, {}).abort_reason, "");
  EXPECT_NEAR(w.robot_state().finger_width, 0.11, 0.002);
}

TEST_F(WideGripper, ThePlannersAcceptAnOpeningUpToTheNewStroke) {
  planners::RobotModel narrow(planners::kRobotFile, shipped), w(planners::kRobotFile, wide);
  const planners::CollisionWorld world(planners::kSceneFile);
  planners::GraspRequest r;
  r.tcp = planners::downward_tcp({0.5, 0.0, 0.1}, Eigen::Vector3d::UnitX());
  r.opening_m = 0.11;
  const planners::PlannerOptions o;
  EXPECT_EQ(plan_grasp(narrow, world, planners::RobotModel::kHome, r, o).status, planners::PlanStatus::INVALID_REQUEST);
  EXPECT_NE(plan_grasp(w, world, planners::RobotModel::kHome, r, o).status, planners::PlanStatus::INVALID_REQUEST);
}

// A flat box 10 cm wide: wider than the shipped stroke; the new one opens a centimetre
// wider on each side (the planners pad the hand by 5 mm).
const Eigen::Vector3d kBox(0.10, 0.16, 0.05);

TEST_F(WideGripper, GraspDetectionFindsGraspsThatFitTheNewStroke) {
  std::vector<float> xyz, normals;
  exg::testing::box_faces({0.5, 0, 0.01 + kBox.z() / 2}, kBox, xyz, normals);
  grasping::PlanarParams planar;
  EXPECT_TRUE(detect_planar_grasps(xyz, normals, 0.01, planar).empty());
  planar.gripper = wide;
  EXPECT_FALSE(detect_planar_grasps(xyz, normals, 0.01, planar).empty());

  grasping::AntipodalParams sampler;
  EXPECT_TRUE(grasping::antipodal_contacts(xyz, normals, sampler).pairs.empty());
  sampler.gripper = wide;
  EXPECT_FALSE(grasping::antipodal_contacts(xyz, normals, sampler).pairs.empty());
}

// The reachable grasps the pose reasoner finds on the box as it lies.
int grasps_as_it_lies(const GripperFacts& gripper) {
  grasping::GraspModels models(gripper);
  pose_reasoner::ReasonerParams p;
  p.sampler.gripper = gripper;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(0.5, 0, 0.01 + kBox.z() / 2);
  models.world.set_object({pose, kBox});
  const auto d = pose_reasoner::reason_goal(pose, kBox, models.robot, models.world, models.hand, p);
  for (const auto& c : d.candidates)
    if (c.face == "-z" && c.rotation_rad == 0) return c.grasps;
  ADD_FAILURE() << "the pose as it lies was not weighed";
  return -1;
}

TEST_F(WideGripper, PoseReasoningFindsTheBoxGraspableAsItLies) {
  EXPECT_EQ(grasps_as_it_lies(shipped), 0);
  EXPECT_GT(grasps_as_it_lies(wide), 0);
}

TEST_F(WideGripper, TrainingJudgesAFlatBoxGraspable) {
  // The first benchmark box narrow enough for the new stroke.
  uint64_t seed = 0;
  while (std::min(sim::sample_episode(seed).size[0], sim::sample_episode(seed).size[1]) > 0.105) ++seed;
  auto graspable_after_a_lift = [&](const GripperFacts& gripper) {
    reposer_learned::EnvParams p;
    p.gripper = gripper;
    reposer_learned::TrainEnv env(p);
    EXPECT_EQ(env.grasp_models().robot.gripper().stroke_m, gripper.stroke_m);
    if (!env.reset(seed)) return false;
    // The hand touches a point and moves straight up: the box stays where it lies.
    for (int point = 0; point < env.observation().object_points; ++point)
      if (env.clear(point, {0, 0, 1})) return env.step(point, {0, 0, 1}).graspable;
    ADD_FAILURE() << "no clear push";
    return false;
  };
  EXPECT_FALSE(graspable_after_a_lift(shipped));
  EXPECT_TRUE(graspable_after_a_lift(wide));
}

TEST_F(WideGripper, TheExecutiveOpensToTheNewStroke) {
  auto openings = [](const GripperFacts& gripper) {
    exg::testing::FakeEpisodeSystem system;
    system.grasps_per_look = {{exg::testing::FakeEpisodeSystem::grasp_at(0.5, 0.095)}};
    executive::EpisodeOptions o;
    o.gripper = gripper;
    EXPECT_TRUE(executive::EpisodeMachine(system, 1, "none", o).run().grasped);
    return std::pair{system.commands.front().gripper.width, system.plans.front().grasp.opening};
  };
  EXPECT_EQ(openings(shipped), std::pair(0.08, 0.08)) << "let go at the stroke; a 9.5 cm grasp opens no wider";
  EXPECT_EQ(openings(wide), std::pair(kStroke, 0.095 + 0.02));
}

}  // namespace
}  // namespace exg
