// perception::Perception over DDS on the sim's clouds; bad clouds keep it serving;
// grasping::Grasping certifies the perceived flat box ungraspable, and
// pose_reasoner::PoseReasoner finds a graspable resting pose for it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "runtime/container/container.hpp"
#include "tests/support/wait.hpp"

namespace {

using namespace std::chrono_literals;
using namespace exg::msg;

TEST(PerceptionComponent, EstimatesTheBoxFromTheSimsCloudAndSurvivesBadInput) {
  exg::container::Container c("perception_test_container");
  for (const auto& s : exg::container::parse_specs(YAML::Load(
           "[{type: sim::Sim, name: sim, state: active, params: {publish_rate_hz: 0}},"
           " {type: perception::Perception, name: perception, state: active, remaps: {points: exg/sim/points}},"
           " {type: grasping::Grasping, name: grasping, state: active},"
           " {type: pose_reasoner::PoseReasoner, name: pose_reasoner, state: active}]")))
    c.load(s);
  exg::dds::Participant pp("perception_component_test");
  exg::dds::Client<ResetRequest, ResetReply> reset(pp, "exg/sim/reset");
  exg::dds::Client<CaptureRequest, CaptureReply> capture(pp, "exg/sim/capture");
  exg::dds::Client<PerceiveRequest, PerceiveReply> perceive(pp, "exg/perception/perceive");
  exg::dds::Reader<GroundTruth> truth(pp, "exg/sim/ground_truth", exg::dds::QosProfile::state);

  ASSERT_TRUE(reset.call(ResetRequest{{}, 4}, 30s).status.ok);
  const auto cloud = capture.call({}, 30s).cloud;
  PerceiveRequest req;
  req.cloud = cloud;
  auto rep = perceive.call(req, 30s);
  ASSERT_TRUE(rep.status.ok) << rep.status.message;
  const GroundTruth t =
      exg::testing::first_sample(truth, [](const GroundTruth& g) { return g.seed == 4; }, 3s).value_or(GroundTruth{});
  ASSERT_EQ(t.seed, 4u);
  std::array<double, 3> fit{rep.object.box_size.x, rep.object.box_size.y, rep.object.box_size.z};
  std::array<double, 3> real{t.box_size.x, t.box_size.y, t.box_size.z};
  std::sort(fit.begin(), fit.end());
  std::sort(real.begin(), real.end());
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(fit[i], real[i], 0.01);
  EXPECT_EQ(rep.object.method, "box");
  EXPECT_EQ(rep.object.visible.size(), rep.object.visible_normals.size());

  // The planar baseline certifies the flat box ungraspable.
  exg::dds::Client<DetectPlanarRequest, DetectPlanarReply> planar(pp, "exg/grasping/detect_planar");
  auto grasps = planar.call(DetectPlanarRequest{{}, rep.object}, 30s);
  ASSERT_TRUE(grasps.status.ok) << grasps.status.message;
  EXPECT_TRUE(grasps.grasps.empty());
  EXPECT_FALSE(planar.call(DetectPlanarRequest{}, 30s).status.ok) << "an empty object is an error";

  // Lying flat, no 6-DoF grasp either; the pose reasoner would stand it on a side.
  exg::dds::Client<Detect6DofRequest, Detect6DofReply> six(pp, "exg/grasping/detect_6dof");
  const auto six_rep = six.call(Detect6DofRequest{{}, rep.object}, 30s);
  ASSERT_TRUE(six_rep.status.ok) << six_rep.status.message;
  EXPECT_TRUE(six_rep.grasps.empty());
  exg::dds::Client<ReasonRequest, ReasonReply> reason(pp, "exg/pose_reasoner/reason");
  const auto goal = reason.call(ReasonRequest{{}, rep.object}, 60s);
  ASSERT_TRUE(goal.status.ok) << goal.status.message;
  EXPECT_TRUE(goal.goal.found);
  EXPECT_GT(goal.goal.rotation, 1.0) << "tilted onto a side";
  EXPECT_FALSE(goal.goal.top_grasps.empty());
  EXPECT_FALSE(goal.goal.rejected.empty());

  req.cloud.points.assign(300, NAN);
  rep = perceive.call(req, 30s);
  EXPECT_FALSE(rep.status.ok);
  EXPECT_EQ(rep.status.message, "all 100 points are NaN or Inf");
  req.cloud = PointCloud{};  // empty: the last cloud on exg/sim/points (the capture above)
  rep = perceive.call(req, 30s);
  EXPECT_TRUE(rep.status.ok) << rep.status.message;
}

}  // namespace
