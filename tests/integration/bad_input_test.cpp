// Bad requests to every service of the running system (bringup/eval.yaml): empty,
// NaN/Inf, huge and inconsistent clouds and poses, trajectories outside the arm's
// limits, unknown reposer names. Each gets an error reply that says what is wrong,
// and afterwards the system still runs a whole episode.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "exg/msg/types.hpp"
#include "runtime/dds/service.hpp"
#include "tests/integration/exg_cli.hpp"

namespace {

using namespace std::chrono_literals;
using namespace exg::msg;
using exg::dds::Client;
using exg::testing::eventually;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

class BadInput : public ::testing::Test {
 protected:
  exg::testing::Launch launch_{std::string(EXG_SOURCE_DIR) + "/bringup/eval.yaml"};
  exg::dds::Participant pp_{"bad_input_test"};
  const std::array<double, 7> good_joints_{};  // zeros: finite, so only the object is wrong

  void SetUp() override {
    ASSERT_TRUE(launch_.started());
    Client<GetStateRequest, GetStateReply> executive(pp_, "exg/executive/get_state");
    ASSERT_TRUE(eventually([&] {
      try {
        return executive.call({}, 1s).state == LifecycleStateId::ACTIVE;
      } catch (const exg::dds::ServiceError&) {
        return false;
      }
    }, 60s));
  }

  // A real object to spoil: the scene of seed 0 as perception fits it.
  ObjectEstimate object() {
    Client<ResetRequest, ResetReply> reset(pp_, "exg/sim/reset");
    Client<CaptureRequest, CaptureReply> capture(pp_, "exg/sim/capture");
    Client<PerceiveRequest, PerceiveReply> perceive(pp_, "exg/perception/perceive");
    EXPECT_TRUE(reset.call(ResetRequest{{}, 0}, 30s).status.ok);
    PerceiveRequest req;
    req.cloud = capture.call({}, 30s).cloud;
    const auto rep = perceive.call(req, 30s);
    EXPECT_TRUE(rep.status.ok) << rep.status.message;
    return rep.object;
  }
};

// Each request gets an error reply whose message contains `says`.
template <class Req, class Rep>
void expect_errors(Client<Req, Rep>& client, const std::vector<std::pair<Req, std::string>>& cases) {
  for (const auto& [req, says] : cases) {
    const Rep rep = client.call(req, 60s);  // a ServiceError (no answer) fails the test
    EXPECT_FALSE(rep.status.ok) << client.name() << ": expected an error mentioning '" << says << "'";
    EXPECT_NE(rep.status.message.find(says), std::string::npos)
        << client.name() << ": '" << rep.status.message << "' does not mention '" << says << "'";
  }
}

std::vector<ObjectEstimate> spoiled(const ObjectEstimate& good, std::vector<std::string>* says) {
  std::vector<ObjectEstimate> out;
  auto add = [&](const std::string& what, auto&& spoil) {
    ObjectEstimate o = good;
    spoil(o);
    out.push_back(o);
    says->push_back(what);
  };
  add("object.box_pose.position", [](auto& o) { o.box_pose.position.x = kNaN; });
  add("object.box_pose.orientation", [](auto& o) { o.box_pose.orientation = {0, 0, 0, 0}; });
  add("object.box_pose.orientation", [](auto& o) { o.box_pose.orientation.w = kInf; });
  add("object.box_size", [](auto& o) { o.box_size.y = -0.1; });
  add("object.box_size", [](auto& o) { o.box_size.x = 1e6; });
  add("object.completed", [](auto& o) { o.completed[4] = std::numeric_limits<float>::quiet_NaN(); });
  add("object.completed", [](auto& o) { o.completed.pop_back(); });
  add("object.completed_normals", [](auto& o) { o.completed_normals.resize(o.completed_normals.size() - 3); });
  add("object.visible", [](auto& o) { o.visible[0] = std::numeric_limits<float>::infinity(); });
  add("object.floor_z", [](auto& o) { o.floor_z = kNaN; });
  return out;
}

TEST_F(BadInput, EveryServiceAnswersBadRequestsWithAnErrorAndStaysUp) {
  const ObjectEstimate good = object();
  ASSERT_FALSE(good.completed.empty());
  std::vector<std::string> says;
  const auto objects = spoiled(good, &says);

  {  // Perception: clouds.
    Client<PerceiveRequest, PerceiveReply> perceive(pp_, "exg/perception/perceive");
    PerceiveRequest nan_cloud, odd, normals, huge;
    nan_cloud.cloud.points.assign(3000, std::numeric_limits<float>::quiet_NaN());
    odd.cloud.points = {0.1f, 0.2f};
    normals.cloud.points = {0.5f, 0.0f, 0.1f, 0.5f, 0.01f, 0.1f};
    normals.cloud.normals = {0, 0, 1};
    huge.cloud.points.assign(3 * 2'100'000, 0.5f);
    expect_errors(perceive, {{PerceiveRequest{}, "no cloud given"},
                             {nan_cloud, "NaN or Inf"},
                             {odd, "x y z triples"},
                             {normals, "cloud.normals"},
                             {huge, "at most 2000000"}});
  }
  {  // Grasping, pose reasoning and the reposer: objects.
    Client<DetectPlanarRequest, DetectPlanarReply> planar(pp_, "exg/grasping/detect_planar");
    Client<Detect6DofRequest, Detect6DofReply> six_dof(pp_, "exg/grasping/detect_6dof");
    Client<ReasonRequest, ReasonReply> reason(pp_, "exg/pose_reasoner/reason");
    Client<ProposeRequest, ProposeReply> propose(pp_, "exg/reposer/propose");
    std::vector<std::pair<DetectPlanarRequest, std::string>> a;
    std::vector<std::pair<Detect6DofRequest, std::string>> b;
    std::vector<std::pair<ReasonRequest, std::string>> c;
    std::vector<std::pair<ProposeRequest, std::string>> d;
    for (std::size_t i = 0; i < objects.size(); ++i) {
      a.push_back({DetectPlanarRequest{{}, objects[i]}, says[i]});
      b.push_back({Detect6DofRequest{{}, objects[i]}, says[i]});
      c.push_back({ReasonRequest{{}, objects[i]}, says[i]});
      ProposeRequest p{};
      p.object = objects[i];
      p.goal_pose = good.box_pose;
      p.push_speed = 0.08;
      d.push_back({p, says[i]});
    }
    ProposeRequest bad_goal{};
    bad_goal.object = good;
    bad_goal.goal_pose.orientation = {0, 0, 0, 0};
    bad_goal.push_speed = 0.08;
    d.push_back({bad_goal, "goal_pose.orientation"});
    ProposeRequest bad_joints = bad_goal;
    bad_joints.goal_pose = good.box_pose;
    bad_joints.joints[3] = kNaN;
    d.push_back({bad_joints, "joints"});
    expect_errors(planar, a);
    expect_errors(six_dof, b);
    expect_errors(reason, c);
    expect_errors(propose, d);

    // reposer_learned, swapped in, answers them the same way, and a surface without
    // normals (the policy reads one per point) too; then reposer_mpc again. Its
    // configure loads the policy: 12 s once under ASan on a loaded machine, past
    // `lifecycle set`'s default 5 s, and loading the plugin (libtorch) took 9 s once
    // beside td3_test and eval_test, so each step may take a minute.
    for (const char* step : {"component load eval_container reposer_learned::ReposerLearned --name reposer_learned --timeout 60",
                             "lifecycle set reposer_learned configure --timeout 60",
                             "lifecycle set reposer_mpc deactivate --timeout 60",
                             "lifecycle set reposer_learned activate --timeout 60"}) {
      const auto [code, out] = exg::testing::run_exg(step);
      ASSERT_EQ(code, 0) << step << ": " << out;
    }
    ProposeRequest no_normals = bad_joints;
    no_normals.joints[3] = good_joints_[3];
    no_normals.object.completed_normals.clear();
    d.push_back({no_normals, "a normal per point"});
    expect_errors(propose, d);
    for (const char* step : {"lifecycle set reposer_learned deactivate --timeout 60",
                             "lifecycle set reposer_mpc activate --timeout 60"}) {
      const auto [code, out] = exg::testing::run_exg(step);
      ASSERT_EQ(code, 0) << step << ": " << out;
    }
  }
  {  // Motion: starts, goals and primitives.
    Client<PlanRequest, PlanReply> plan(pp_, "exg/motion/plan");
    PlanRequest goal{};
    goal.kind = PrimitiveKind::PRIMITIVE_JOINT_GOAL;
    goal.start = {0, -0.5, 0, -2.2, 0, 1.7, 0.8};
    goal.joint_goal = goal.start;
    PlanRequest nan_start = goal, far_start = goal, far_goal = goal, long_timeout = goal;
    nan_start.start[2] = kNaN;
    far_start.start[0] = 10;  // beyond the joint's limit
    far_goal.joint_goal[3] = 2.0;
    long_timeout.timeout = 1e9;
    PlanRequest push = goal;
    push.kind = PrimitiveKind::PRIMITIVE_PUSH;
    push.push.contact = {0.5, 0, 0.1};
    push.push.normal = {0, 0, 1};
    push.push.motion = {kNaN, 0, 0};
    PlanRequest grasp = goal;
    grasp.kind = PrimitiveKind::PRIMITIVE_GRASP;
    grasp.grasp.tcp = good.box_pose;
    grasp.grasp.tcp.position.z = kInf;
    PlanRequest world = goal;
    world.world.has_box = true;
    world.world.box_pose = good.box_pose;
    world.world.box_size = {0, 0.1, 0.1};
    expect_errors(plan, {{nan_start, "start"},
                         {far_start, "start: outside the joint limits"},
                         {far_goal, "goal: outside the joint limits"},
                         {long_timeout, "timeout"},
                         {push, "push.motion"},
                         {grasp, "grasp.tcp"},
                         {world, "world.box_size"}});
  }
  {  // The sim: trajectories outside the arm's limits, odd pushes and grips.
    Client<ExecuteRequest, ExecuteReply> execute(pp_, "exg/sim/execute");
    ExecuteRequest beyond{}, nan_time{}, empty{}, backwards{}, grip{}, push{};
    beyond.kind = nan_time.kind = empty.kind = backwards.kind = ExecuteKind::EXECUTE_TRAJECTORY;
    TrajectoryPoint p{};
    p.time_from_start = 1.0;
    p.positions = {0, -0.5, 0, -2.2, 0, 1.7, 0.8};
    beyond.trajectory.points = {p};
    beyond.trajectory.points[0].positions[1] = 3.0;
    nan_time.trajectory.points = {p};
    nan_time.trajectory.points[0].time_from_start = kNaN;
    backwards.trajectory.points = {p, p};
    backwards.trajectory.points[1].time_from_start = 0.5;
    grip.kind = ExecuteKind::EXECUTE_GRIPPER;
    grip.gripper.width = 1.0;
    push.kind = ExecuteKind::EXECUTE_PUSH;
    push.push = CartesianPush{{kNaN, 0, 0}, 0.05, 0.05, 10};
    expect_errors(execute, {{beyond, "joint2 = 3 rad is outside its limits"},
                            {nan_time, "NaN or Inf in the trajectory"},
                            {empty, "no points"},
                            {backwards, "time_from_start must increase"},
                            {grip, "gripper width"},
                            {push, "push direction"}});
  }
  Client<RunEpisodeRequest, RunEpisodeReply> run(pp_, "exg/executive/run_episode");
  expect_errors(run, {{RunEpisodeRequest{{}, 0, "no such reposer", 0}, "kind name"},
                      {RunEpisodeRequest{{}, 0, "learned", 1}, "the active one is 'mpc'"},
                      {RunEpisodeRequest{{}, 0, "none", -3}, "max_steps"}});

  // Still up, all of it: a whole episode runs as it always does.
  const auto rep = run.call(RunEpisodeRequest{{}, 0, "none", 0}, 120s);
  ASSERT_TRUE(rep.status.ok) << rep.status.message;
  EXPECT_TRUE(rep.result.failure_reason == "no_grasp" || rep.result.failure_reason == "not_certified")
      << rep.result.failure_reason << ": " << rep.result.failure_detail;
}

}  // namespace
