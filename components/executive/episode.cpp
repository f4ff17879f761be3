#include "components/executive/episode.hpp"

#include <algorithm>
#include <stdexcept>

namespace exg::executive {

using namespace exg::msg;
using Clock = std::chrono::steady_clock;

namespace {

// Thrown by a stage to end the episode with `reason`.
struct StageFailure : std::runtime_error {
  StageFailure(std::string why, const std::string& detail) : std::runtime_error(detail), reason(std::move(why)) {}
  std::string reason;
};

template <class Rep>
Rep checked(Rep rep, const char* reason) {
  if (!rep.status.ok) throw StageFailure(reason, rep.status.message);
  return rep;
}

}  // namespace

EpisodeRunner::EpisodeRunner(dds::Participant& pp)
    : reset_(pp, "exg/sim/reset"),
      capture_(pp, "exg/sim/capture"),
      perceive_(pp, "exg/perception/perceive"),
      planar_(pp, "exg/grasping/detect_planar"),
      grasps_(pp, "exg/grasping/detect_6dof"),
      reason_(pp, "exg/pose_reasoner/reason"),
      plan_(pp, "exg/motion/plan"),
      execute_(pp, "exg/sim/execute") {}

EpisodeResult EpisodeRunner::run(uint64_t seed, const std::string& reposer, const EpisodeOptions& o) {
  EpisodeResult result;
  result.seed = seed;
  result.reposer = reposer;
  std::string stage = "reset";
  auto t0 = Clock::now();
  auto next = [&](const std::string& s) {
    result.stages.push_back(StageTime{stage, std::chrono::duration<double>(Clock::now() - t0).count()});
    stage = s;
    t0 = Clock::now();
  };
  const auto timeout = o.service_timeout;
  try {
    checked(reset_.call(ResetRequest{{}, seed}, timeout), "reset_failed");
    next("capture");
    const auto cloud = checked(capture_.call({}, timeout), "capture_failed").cloud;
    next("perceive");
    PerceiveRequest pr;
    pr.cloud = cloud;
    const ObjectEstimate object = checked(perceive_.call(pr, timeout), "perception_failed").object;
    next("certify");
    const auto planar = checked(planar_.call(DetectPlanarRequest{{}, object}, timeout), "certify_failed");
    result.certified = planar.grasps.empty();
    if (!result.certified) throw StageFailure("not_certified", "the planar baseline grasps it at the start");
    next("reason");
    const auto goal = reason_.call(ReasonRequest{{}, object}, timeout);
    result.goal_found = goal.goal.found;
    result.goal_face = goal.goal.face;
    result.goal_pose = goal.goal.pose;
    if (reposer != "none") throw StageFailure("unknown_reposer", "reposer '" + reposer + "' is not available yet");
    next("detect_grasps");
    const auto grasps = checked(grasps_.call(Detect6DofRequest{{}, object}, timeout), "grasp_detection_failed").grasps;
    result.grasp_candidates = static_cast<uint32_t>(grasps.size());
    if (grasps.empty()) throw StageFailure("no_grasp", "no 6-DoF grasp on the object as it lies");

    next("plan_grasp");
    // Where the arm is: the reply of an (idle) gripper opening says.
    ExecuteRequest open{};
    open.kind = ExecuteKind::EXECUTE_GRIPPER;
    open.gripper = {0.08, 0};
    const auto start = checked(execute_.call(open, timeout), "execute_failed").final_state;
    PlanReply plan;
    std::string last_error;
    for (std::size_t g = 0; g < grasps.size() && static_cast<int>(g) < o.max_grasp_attempts; ++g) {
      ++result.grasp_attempts;
      PlanRequest req{};
      req.start = start.positions;
      req.kind = PrimitiveKind::PRIMITIVE_GRASP;
      req.grasp.tcp = grasps[g].tcp;
      req.grasp.opening = std::min(0.08, grasps[g].width + 0.02);
      req.world.has_box = true;
      req.world.box_pose = object.box_pose;
      req.world.box_size = object.box_size;
      plan = plan_.call(req, o.plan_timeout);
      if (plan.status.ok) break;
      last_error = plan.status.message;
    }
    if (!plan.status.ok) throw StageFailure("plan_failed", last_error);

    next("execute_grasp");
    ExecuteReply done;
    for (const auto& seg : plan.segments) {
      ExecuteRequest ex{};
      if (seg.is_gripper) {
        ex.kind = ExecuteKind::EXECUTE_GRIPPER;
        ex.gripper = {seg.gripper_width, 0};
      } else {
        ex.kind = ExecuteKind::EXECUTE_TRAJECTORY;
        ex.trajectory = seg.trajectory;
      }
      done = execute_.call(ex, timeout);
      if (!done.status.ok) throw StageFailure("execute_failed", seg.label + ": " + done.status.message);
    }

    next("hold");
    ExecuteRequest hold{};
    hold.kind = ExecuteKind::EXECUTE_TRAJECTORY;
    TrajectoryPoint still{};
    still.time_from_start = o.hold_s;
    still.positions = done.final_state.positions;
    hold.trajectory.points = {still};
    hold.trajectory.goal_tolerance = 0.1;
    done = execute_.call(hold, timeout);
    result.grasped = done.object_between_fingers;
    if (!result.grasped) throw StageFailure("dropped", "the object is not between the fingers after the hold");
  } catch (const StageFailure& f) {
    result.failure_reason = f.reason;
    result.failure_detail = f.what();
  } catch (const dds::ServiceError& e) {
    result.failure_reason = stage + (e.kind() == dds::ServiceError::Kind::timeout ? "_timeout" : "_unavailable");
    result.failure_detail = e.what();
  }
  next("done");  // records the last (or failing) stage's time
  return result;
}

}  // namespace exg::executive
