#include "components/executive/episode.hpp"

#include <algorithm>
#include <stdexcept>

#include "components/executive/grasp_judgement.hpp"
#include "components/reposing/goal_flow.hpp"
#include "components/reposing/seeds.hpp"
#include "exg/msg/eigen.hpp"

namespace exg::executive {

using namespace exg::msg;
using Clock = std::chrono::steady_clock;

namespace {

// Straight up off whatever the hand presses on: the pads may be pinned on the floor
// or the box, so the sim's usual push force limit would stop it at once.
constexpr double kRetreatForceN = 500;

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

WorldDescription world_of(const ObjectEstimate& object) {
  WorldDescription w{};
  w.has_box = true;
  w.box_pose = object.box_pose;
  w.box_size = object.box_size;
  return w;
}

}  // namespace

EpisodeRunner::EpisodeRunner(dds::Participant& pp, const std::string& manager, const std::string& self)
    : watch_(manager.empty() ? nullptr : std::make_unique<lifecycle_manager::LossWatch>(pp, manager, self)),
      reset_(pp, "exg/sim/reset"),
      capture_(pp, "exg/sim/capture"),
      perceive_(pp, "exg/perception/perceive"),
      planar_(pp, "exg/grasping/detect_planar"),
      grasps_(pp, "exg/grasping/detect_6dof"),
      reason_(pp, "exg/pose_reasoner/reason"),
      plan_(pp, "exg/motion/plan"),
      execute_(pp, "exg/sim/execute"),
      propose_(pp, "exg/reposer/propose") {}

EpisodeResult EpisodeRunner::run(uint64_t seed, const std::string& reposer, const EpisodeOptions& o) {
  const auto seconds = [](std::chrono::milliseconds d) { return std::to_string(d.count() / 1000) + " s"; };
  auto lost_result = [&](const std::string& detail) {
    EpisodeResult r;
    r.seed = seed;
    r.reposer = reposer;
    r.failure_reason = "component_lost";
    r.failure_detail = detail;
    return r;
  };
  // Lost before it begins (the loss came after the last episode's last call).
  if (watch_ && !watch_->lost().empty()) {
    const std::string who = watch_->describe_lost();
    if (!watch_->wait_restored(o.restore_timeout))
      return lost_result("lost before the episode and not restored within " + seconds(o.restore_timeout) + ": " + who);
  }
  EpisodeResult result = attempt(seed, reposer, o);
  if (result.failure_reason != "component_lost") return result;
  const Interruption interrupted{result.stages.empty() ? "" : result.stages.back().stage, result.failure_detail};
  if (!watch_->wait_restored(o.restore_timeout)) {
    result.failure_detail += "; not restored within " + seconds(o.restore_timeout);
    result.interruptions.push_back(interrupted);
    return result;
  }
  result = attempt(seed, reposer, o);
  result.interruptions.insert(result.interruptions.begin(), interrupted);
  return result;
}

EpisodeResult EpisodeRunner::attempt(uint64_t seed, const std::string& reposer, const EpisodeOptions& o) {
  const uint64_t losses_before = watch_ ? watch_->losses() : 0;
  abandon_ = [this, losses_before] { return watch_ && watch_->losses() != losses_before; };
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
  // Every command goes through here: the sim clock at its end is the episode's end so
  // far (the evaluator waits for the ground truth up to it).
  auto execute = [&](const ExecuteRequest& req) {
    ExecuteReply rep = call(execute_, req, timeout);
    const Time& t = rep.final_state.header.stamp;
    if (t.sec != 0 || t.nanosec != 0) result.sim_end = t;  // a refused command has no state
    return rep;
  };

  // Runs plan segments in turn; the first that stops early ends the run and says why.
  // `widths`, when given, gets the finger widths from the last close on: the close's
  // final width, then each later segment's span.
  auto execute_segments = [&](const std::vector<PlanSegment>& segments, ExecuteReply& last,
                              std::vector<WidthSpan>* widths = nullptr) -> std::string {
    for (const auto& seg : segments) {
      ExecuteRequest ex{};
      if (seg.is_gripper) {
        ex.kind = ExecuteKind::EXECUTE_GRIPPER;
        ex.gripper = {seg.gripper_width, 0};
      } else {
        ex.kind = ExecuteKind::EXECUTE_TRAJECTORY;
        ex.trajectory = seg.trajectory;
      }
      last = execute(ex);
      if (widths && seg.is_gripper && seg.gripper_width == 0) {
        widths->assign(1, {last.final_state.finger_width, last.final_state.finger_width});
      } else if (widths && !widths->empty()) {
        widths->push_back({last.min_finger_width, last.max_finger_width});
      }
      if (!last.status.ok) return seg.label + ": " + last.status.message;
    }
    return "";
  };
  // Opens the gripper (letting go of anything); the reply says where the arm is.
  auto open_gripper = [&] {
    ExecuteRequest open{};
    open.kind = ExecuteKind::EXECUTE_GRIPPER;
    open.gripper = {0.08, 0};
    return checked(execute(open), "execute_failed").final_state;
  };
  // Straight up by `distance`, off whatever the hand presses on.
  auto back_up = [&](double distance) {
    ExecuteRequest up{};
    up.kind = ExecuteKind::EXECUTE_PUSH;
    up.push = CartesianPush{{0, 0, 1}, distance, o.push_speed_mps, kRetreatForceN};
    return execute(up).final_state;
  };
  // Capture and perceive; with a `reference_size` (the first fit's), the box's axes are
  // put in the first fit's order, which the goal pose refers to.
  auto observe = [&](const Vector3* reference_size) {
    next("capture");
    const auto cloud = checked(call(capture_, {}, timeout), "capture_failed").cloud;
    next("perceive");
    PerceiveRequest pr;
    pr.cloud = cloud;
    ObjectEstimate object = checked(call(perceive_, pr, timeout), "perception_failed").object;
    if (!reference_size) return object;
    Eigen::Vector3d size;
    object.box_pose = to_msg(reposing::align_axes(from_msg(object.box_pose), from_msg(object.box_size),
                                                  from_msg(*reference_size), &size));
    object.box_size = to_msg(size);
    return object;
  };

  try {
    result.sim_end = checked(call(reset_, ResetRequest{{}, seed}, timeout), "reset_failed").sim_time;
    ObjectEstimate object = observe(nullptr);
    const Vector3 first_size = object.box_size;
    next("certify");
    const auto planar = checked(call(planar_, DetectPlanarRequest{{}, object}, timeout), "certify_failed");
    result.certification = planar.grasps.empty() ? Certification::UNGRASPABLE : Certification::GRASPABLE;
    if (!planar.grasps.empty()) throw StageFailure("not_certified", "the planar baseline grasps it at the start");
    next("reason");
    const auto goal = call(reason_, ReasonRequest{{}, object}, timeout);
    result.goal_found = goal.goal.found;
    result.goal_face = goal.goal.face;
    result.goal_pose = goal.goal.pose;
    const bool reposing = reposer != "none";
    if (reposing && !goal.goal.found) throw StageFailure("no_goal", goal.status.message);
    const Eigen::Isometry3d goal_pose = reposing ? from_msg(goal.goal.pose) : Eigen::Isometry3d::Identity();
    auto flow_of = [&](const ObjectEstimate& obj) {
      const Eigen::Isometry3d pose = from_msg(obj.box_pose);
      return reposing::goal_flow(reposing::object_points(obj.completed, pose), pose, goal_pose);
    };
    if (reposing) result.initial_goal_flow = flow_of(object);
    RobotState arm = open_gripper();
    const RobotState home = arm;
    // Out of the cameras' view before looking again: back to where the episode began.
    auto go_home = [&](const RobotState& from) {
      next("return");
      PlanRequest back{};
      back.start = from.positions;
      back.kind = PrimitiveKind::PRIMITIVE_JOINT_GOAL;
      back.joint_goal = home.positions;  // the box has moved: no object to avoid but what the pads may brush
      auto path = call(plan_, back, o.plan_timeout);
      if (!path.status.ok && path.result == PlanStatusId::PLAN_START_IN_COLLISION) {
        // Still touching a wall or the box: straight up first, then plan again.
        back.start = back_up(0.08).positions;
        path = call(plan_, back, o.plan_timeout);
      }
      if (!path.status.ok) throw StageFailure("return_failed", path.status.message);
      ExecuteReply done;
      if (auto w = execute_segments(path.segments, done); !w.empty()) throw StageFailure("return_failed", w);
      return done.final_state;
    };
    const int steps = reposing ? std::max(0, o.max_steps) : 0;
    std::vector<Eigen::Vector3d> slipped;  // where grasps that slipped had the TCP
    auto slipped_near = [&](const Eigen::Vector3d& tcp) {
      return std::any_of(slipped.begin(), slipped.end(), [&](const Eigen::Vector3d& s) { return (s - tcp).norm() < 0.02; });
    };

    for (int step = 0;; ++step) {
      next("detect_grasps");
      const auto grasps = checked(call(grasps_, Detect6DofRequest{{}, object}, timeout), "grasp_detection_failed").grasps;
      result.grasp_candidates = static_cast<uint32_t>(grasps.size());
      if (!result.steps.empty()) result.steps.back().grasp_candidates = result.grasp_candidates;
      if (!grasps.empty()) {
        next("plan_grasp");
        PlanReply plan;
        std::string last_error = "every grasp there is lies where one slipped before";
        Eigen::Vector3d planned_at = Eigen::Vector3d::Zero();
        for (std::size_t g = 0, tried = 0; g < grasps.size() && static_cast<int>(tried) < o.max_grasp_attempts; ++g) {
          const Eigen::Vector3d at = from_msg(grasps[g].tcp).translation();
          if (slipped_near(at)) continue;
          ++tried;
          ++result.grasp_attempts;
          PlanRequest req{};
          req.start = arm.positions;
          req.kind = PrimitiveKind::PRIMITIVE_GRASP;
          req.grasp.tcp = grasps[g].tcp;
          req.grasp.opening = std::min(0.08, grasps[g].width + 0.02);
          req.world = world_of(object);
          plan = call(plan_, req, o.plan_timeout);
          if (plan.status.ok) {
            planned_at = at;
            break;
          }
          last_error = plan.status.message;
        }
        if (plan.status.ok) {
          next("execute_grasp");
          ExecuteReply done;
          std::vector<WidthSpan> widths;
          if (auto why = execute_segments(plan.segments, done, &widths); !why.empty())
            throw StageFailure("execute_failed", why);
          next("hold");
          ExecuteRequest hold{};
          hold.kind = ExecuteKind::EXECUTE_TRAJECTORY;
          TrajectoryPoint still{};
          still.time_from_start = o.hold_s;
          still.positions = done.final_state.positions;
          hold.trajectory.points = {still};
          hold.trajectory.goal_tolerance = 0.1;
          done = execute(hold);
          if (!widths.empty()) widths.push_back({done.min_finger_width, done.max_finger_width});
          const std::string not_held = judge_grasp(widths, o.grasp_judgement);
          result.grasped = not_held.empty();
          if (result.grasped) break;
          if (step >= steps) throw StageFailure("dropped", not_held);
          // It slipped: let go, look again and carry on while steps remain, with
          // another grasp (the same one on a box that has not moved slips again).
          ++result.drops;
          slipped.push_back(planned_at);
          arm = go_home(open_gripper());
          object = observe(&first_size);
          continue;
        }
        // No plan for the grasps there are: re-pose further while steps remain.
        if (step >= steps) throw StageFailure("plan_failed", last_error);
      }
      if (step >= steps) {
        if (!reposing) throw StageFailure("no_grasp", "no 6-DoF grasp on the object as it lies");
        throw StageFailure("no_grasp_after_reposing",
                           "no graspable pose after " + std::to_string(steps) + " re-posing steps");
      }

      next("propose");
      ReposeStep record{};
      ProposeRequest ask{};
      ask.object = object;
      ask.goal_pose = goal.goal.pose;
      ask.joints = arm.positions;
      ask.step = step;
      ask.push_speed = o.push_speed_mps;
      ask.push_standoff = o.push_standoff_m;
      ask.rng_seed = reposing::mix_seed(seed, static_cast<uint64_t>(step));
      const auto proposal = checked(call(propose_, ask, o.propose_timeout), "reposer_failed");
      // Whichever reposer is active answers: one of another kind than asked for (a typo,
      // or a swap not made) ends the episode rather than quietly standing in.
      if (proposal.reposer != reposer)
        throw StageFailure("wrong_reposer", "asked for reposer '" + reposer + "', but the active one is '" +
                                                proposal.reposer + "' (" + proposal.component +
                                                "); activate the other with `exg lifecycle swap " +
                                                proposal.component + " <its name>`");
      result.reposer = proposal.reposer;
      record.component = proposal.component;
      record.decision_time = proposal.decision_time;
      record.rollouts = proposal.rollouts;
      record.predicted_goal_flow = proposal.predicted_goal_flow;
      if (!proposal.found) {
        // Nothing the arm can carry out this time; the next step samples afresh.
        record.outcome = "no_action";
        record.detail = proposal.status.message;
        record.goal_flow = flow_of(object);
        result.steps.push_back(record);
        continue;
      }
      record.action = proposal.action;

      next("plan_push");
      PlanRequest req{};
      req.start = arm.positions;
      req.kind = PrimitiveKind::PRIMITIVE_PUSH;
      req.push = PushPrimitive{proposal.action.contact, proposal.action.normal, proposal.action.motion,
                               o.push_standoff_m, o.push_speed_mps};
      req.world = world_of(object);
      const auto plan = call(plan_, req, o.plan_timeout);
      if (!plan.status.ok) {
        record.outcome = "plan_failed";
        record.detail = plan.status.message;
      } else {
        next("execute_push");
        ExecuteReply done;
        const std::string why = execute_segments(plan.segments, done);
        record.outcome = why.empty() ? "executed" : "blocked";
        record.detail = why;
        // Stopped early, perhaps pressing on the box: back straight up before anything else.
        arm = go_home(why.empty() ? done.final_state : back_up(0.06));
        object = observe(&first_size);
      }
      record.goal_flow = flow_of(object);
      result.steps.push_back(record);
    }
  } catch (const StageFailure& f) {
    result.failure_reason = f.reason;
    result.failure_detail = f.what();
  } catch (const dds::ServiceError& e) {
    if (e.kind() == dds::ServiceError::Kind::abandoned) {
      result.failure_reason = "component_lost";
      result.failure_detail = "lost during " + stage + ": " + watch_->last_loss();
    } else {
      result.failure_reason = stage + (e.kind() == dds::ServiceError::Kind::timeout ? "_timeout" : "_unavailable");
      result.failure_detail = e.what();
    }
  }
  next("done");  // records the last (or failing) stage's time
  return result;
}

}  // namespace exg::executive
