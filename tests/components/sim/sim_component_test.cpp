// sim::Sim over DDS: reset, capture and execute services, ground truth, bad input.
#include <gtest/gtest.h>

#include <cmath>

#include "runtime/container/container.hpp"
#include "tests/support/wait.hpp"

namespace {

using namespace std::chrono_literals;
using namespace exg::msg;

class SimComponent : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    container_ = new exg::container::Container("sim_test_container");
    auto specs = exg::container::parse_specs(
        YAML::Load("[{type: sim::Sim, name: sim, state: active, params: {publish_rate_hz: 0}}]"));
    container_->load(specs[0]);
  }
  static void TearDownTestSuite() { delete container_; }

  exg::dds::Participant pp_{"sim_component_test"};
  exg::dds::Client<ResetRequest, ResetReply> reset_{pp_, "exg/sim/reset"};
  exg::dds::Client<CaptureRequest, CaptureReply> capture_{pp_, "exg/sim/capture"};
  exg::dds::Client<ExecuteRequest, ExecuteReply> execute_{pp_, "exg/sim/execute"};
  static exg::container::Container* container_;
};
exg::container::Container* SimComponent::container_ = nullptr;

// The ground truth the sim published at its reset to `seed` (empty if none came).
GroundTruth truth_of(exg::dds::Reader<GroundTruth>& r, uint64_t seed) {
  return exg::testing::first_sample(r, [&](const GroundTruth& g) { return g.seed == seed; }, 3s).value_or(GroundTruth{});
}

TEST_F(SimComponent, ResetIsDeterministicAndTruthOnlyOnItsTopic) {
  exg::dds::Reader<GroundTruth> truth(pp_, "exg/sim/ground_truth", exg::dds::QosProfile::state);
  auto rep = reset_.call(ResetRequest{{}, 42}, 30s);
  ASSERT_TRUE(rep.status.ok) << rep.status.message;
  EXPECT_EQ(rep.seed, 42u);
  const auto a = truth_of(truth, 42);
  reset_.call(ResetRequest{{}, 43}, 30s);
  EXPECT_EQ(truth_of(truth, 43).seed, 43u);
  reset_.call(ResetRequest{{}, 42}, 30s);
  const auto b = truth_of(truth, 42);
  EXPECT_EQ(a.seed, 42u);
  EXPECT_EQ(a.box_pose, b.box_pose) << "bit for bit";
  EXPECT_EQ(a.box_size, b.box_size);
  EXPECT_GT(a.box_size.x, 0.08);
}

TEST_F(SimComponent, CaptureGivesAFusedCloud) {
  reset_.call(ResetRequest{{}, 1}, 30s);
  auto rep = capture_.call({}, 30s);
  ASSERT_TRUE(rep.status.ok) << rep.status.message;
  EXPECT_EQ(rep.cloud.header.frame_id, "world");
  EXPECT_EQ(rep.cloud.camera_origins.size(), 3u);
  EXPECT_GT(rep.cloud.points.size(), 3u * 5000);
  EXPECT_EQ(rep.cloud.points.size() % 3, 0u);
}

TEST_F(SimComponent, ExecutesATrajectoryAndAGripperMove) {
  reset_.call(ResetRequest{{}, 2}, 30s);
  ExecuteRequest req;
  req.kind = ExecuteKind::EXECUTE_TRAJECTORY;
  TrajectoryPoint p{};
  p.time_from_start = 1.5;
  p.positions = {0.3, -0.6, 0.0, -2.2, 0.0, 1.6, 0.785};
  req.trajectory.points = {p};
  auto rep = execute_.call(req, 60s);
  ASSERT_TRUE(rep.status.ok) << rep.status.message;
  for (int i = 0; i < 7; ++i) EXPECT_NEAR(rep.final_state.positions[i], p.positions[i], 0.02);
  req.kind = ExecuteKind::EXECUTE_GRIPPER;
  req.gripper = {0.02, 20};
  rep = execute_.call(req, 60s);
  ASSERT_TRUE(rep.status.ok) << rep.status.message;
  EXPECT_NEAR(rep.final_state.finger_width, 0.02, 0.003);
}

TEST_F(SimComponent, BadRequestsGetClearErrorsAndTheSimStaysUp) {
  reset_.call(ResetRequest{{}, 3}, 30s);
  ExecuteRequest req;
  req.kind = ExecuteKind::EXECUTE_TRAJECTORY;
  TrajectoryPoint p{};
  p.time_from_start = 1;
  p.positions = {0, -0.78, 0, -2.35, 0, 1.57, 9.0};
  req.trajectory.points = {p};
  auto rep = execute_.call(req, 30s);
  EXPECT_FALSE(rep.status.ok);
  EXPECT_EQ(rep.status.message, "point 0: joint7 = 9 rad is outside its limits [-2.8973, 2.8973]");
  req.kind = ExecuteKind::EXECUTE_PUSH;
  req.push = {{NAN, 0, 0}, 0.1, 0.1, 0};
  rep = execute_.call(req, 30s);
  EXPECT_FALSE(rep.status.ok);
  EXPECT_EQ(rep.status.message, "push direction is zero, NaN or Inf");
  EXPECT_TRUE(capture_.call({}, 30s).status.ok) << "still serving";
}

}  // namespace
