// motion::Motion over DDS, and a push planned by it and executed by sim::Sim.
#include <gtest/gtest.h>

#include <cmath>

#include "runtime/container/container.hpp"
#include "tests/support/wait.hpp"

namespace {

using namespace std::chrono_literals;
using namespace exg::msg;

constexpr double kHome[7] = {0.0, -0.7854, 0.0, -2.3562, 0.0, 1.5708, 0.7854};

class MotionComponent : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    container_ = new exg::container::Container("motion_test_container");
    for (const auto& s : exg::container::parse_specs(YAML::Load(
             "[{type: motion::Motion, name: motion, state: active},"
             " {type: sim::Sim, name: sim, state: active, params: {publish_rate_hz: 0}}]")))
      container_->load(s);
  }
  static void TearDownTestSuite() { delete container_; }

  PlanRequest request(PrimitiveKind kind) {
    PlanRequest r{};
    std::copy(kHome, kHome + 7, r.start.begin());
    r.kind = kind;
    r.world.has_box = true;
    r.world.box_pose = {{0.5, 0.0, 0.035}, {0, 0, 0, 1}};
    r.world.box_size = {0.15, 0.12, 0.05};
    return r;
  }

  exg::dds::Participant pp_{"motion_component_test"};
  exg::dds::Client<PlanRequest, PlanReply> plan_{pp_, "exg/motion/plan"};
  static exg::container::Container* container_;
};
exg::container::Container* MotionComponent::container_ = nullptr;

TEST_F(MotionComponent, PlansAJointGoal) {
  auto r = request(PrimitiveKind::PRIMITIVE_JOINT_GOAL);
  r.joint_goal = {0.5, -0.5, 0.0, -2.0, 0.0, 1.6, 0.7};
  const auto rep = plan_.call(r, 30s);
  ASSERT_TRUE(rep.status.ok) << rep.status.message;
  ASSERT_EQ(rep.segments.size(), 1u);
  EXPECT_TRUE(rep.segments[0].trajectory.has_velocities);
  EXPECT_NEAR(rep.segments[0].trajectory.points.back().positions[0], 0.5, 1e-9);
}

TEST_F(MotionComponent, TypedFailuresAndBadInputKeepItServing) {
  auto r = request(PrimitiveKind::PRIMITIVE_PUSH);
  r.push = {{2.5, 0, 0.03}, {-1, 0, 0}, {0.05, 0, 0}, 0, 0};
  auto rep = plan_.call(r, 30s);
  EXPECT_FALSE(rep.status.ok);
  EXPECT_EQ(rep.result, PlanStatusId::PLAN_NO_IK);
  EXPECT_EQ(rep.status.message.rfind("NO_IK: ", 0), 0u) << rep.status.message;
  r.planner = "Teleport";
  r.kind = PrimitiveKind::PRIMITIVE_JOINT_GOAL;
  r.joint_goal = {0.5, -0.5, 0.0, -2.0, 0.0, 1.6, 0.7};
  rep = plan_.call(r, 30s);
  EXPECT_EQ(rep.result, PlanStatusId::PLAN_INVALID_REQUEST);
  r.planner = "";
  r.world.box_pose.orientation = {0, 0, 0, 0};
  rep = plan_.call(r, 30s);
  EXPECT_FALSE(rep.status.ok);
  EXPECT_EQ(rep.status.message, "world.box_pose.orientation must be a finite, non-zero quaternion");
  r.world.box_pose.orientation = {0, 0, 0, 1};
  EXPECT_TRUE(plan_.call(r, 30s).status.ok);
}

TEST_F(MotionComponent, PushPlannedByMotionAndExecutedBySimMovesTheBox) {
  exg::dds::Client<ResetRequest, ResetReply> reset(pp_, "exg/sim/reset");
  exg::dds::Client<ExecuteRequest, ExecuteReply> execute(pp_, "exg/sim/execute");
  exg::dds::Reader<GroundTruth> truth(pp_, "exg/sim/ground_truth", exg::dds::QosProfile::state);
  // An episode whose box lies in the open, so a hand fits beside it.
  GroundTruth t;
  for (uint64_t seed = 1; seed < 40 && t.placement != "open"; ++seed) {
    ASSERT_TRUE(reset.call(ResetRequest{{}, seed}, 30s).status.ok);
    t = exg::testing::first_sample(truth, [&](const GroundTruth& g) { return g.seed == seed; }, 3s).value_or(GroundTruth{});
    ASSERT_EQ(t.seed, seed);
  }
  ASSERT_EQ(t.placement, "open");
  // Push along the box's own x axis at mid-height, towards the bin's centre (the
  // evaluator's truth stands in for perception here, which comes later).
  const double yaw = 2 * std::atan2(t.box_pose.orientation.z, t.box_pose.orientation.w);
  // Of the box's four side faces, push at the one with the most room in front of
  // it (a hand must fit between it and the wall), towards the opposite side.
  double best_room = -1, nx = 0, ny = 0, cx = 0, cy = 0;
  for (int f = 0; f < 4; ++f) {
    const double a = yaw + f * M_PI / 2, half = (f % 2 ? t.box_size.y : t.box_size.x) / 2;
    const double ux = std::cos(a), uy = std::sin(a);
    const double fx = t.box_pose.position.x + ux * half, fy = t.box_pose.position.y + uy * half;
    double room = 1e9;  // distance from the face to the bin's inner walls along its normal
    if (ux > 1e-6) room = std::min(room, (0.715 - fx) / ux);
    if (ux < -1e-6) room = std::min(room, (0.285 - fx) / ux);
    if (uy > 1e-6) room = std::min(room, (0.26 - fy) / uy);
    if (uy < -1e-6) room = std::min(room, (-0.26 - fy) / uy);
    if (room > best_room) best_room = room, nx = ux, ny = uy, cx = fx, cy = fy;
  }
  auto r = request(PrimitiveKind::PRIMITIVE_PUSH);
  r.world.box_pose = t.box_pose;
  r.world.box_size = t.box_size;
  r.push = {{cx, cy, t.box_pose.position.z}, {nx, ny, 0}, {-nx * 0.06, -ny * 0.06, 0}, 0, 0};
  const auto plan = plan_.call(r, 60s);
  ASSERT_TRUE(plan.status.ok) << plan.status.message;
  exg::msg::Time end{};  // the sim time the last command ended
  for (const auto& seg : plan.segments) {
    ExecuteRequest ex{};
    if (seg.is_gripper) {
      ex.kind = ExecuteKind::EXECUTE_GRIPPER;
      ex.gripper = {seg.gripper_width, 40};
    } else {
      ex.kind = ExecuteKind::EXECUTE_TRAJECTORY;
      ex.trajectory = seg.trajectory;
    }
    ex.push.max_force = 100;
    const auto done = execute.call(ex, 60s);
    ASSERT_TRUE(done.status.ok) << seg.label << ": " << done.status.message;
    end = done.final_state.header.stamp;
  }
  // The truth the sim published as the last command ended.
  const auto after = exg::testing::first_sample(truth, [&](const GroundTruth& g) { return g.header.stamp == end; }, 3s);
  ASSERT_TRUE(after);
  const double moved = -(after->box_pose.position.x - t.box_pose.position.x) * nx -
                       (after->box_pose.position.y - t.box_pose.position.y) * ny;
  EXPECT_GT(moved, 0.02) << "the box moved along the push";
}

}  // namespace
