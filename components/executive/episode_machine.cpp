#include "components/executive/episode_machine.hpp"

#include <algorithm>
#include <chrono>

#include "components/reposing/goal_flow.hpp"
#include "components/reposing/seeds.hpp"
#include "exg/msg/eigen.hpp"

namespace exg::executive {

using namespace exg::msg;
using Clock = std::chrono::steady_clock;

namespace {

WorldDescription world_of(const ObjectEstimate& object) {
  WorldDescription w{};
  w.has_box = true;
  w.box_pose = object.box_pose;
  w.box_size = object.box_size;
  return w;
}

}  // namespace

const char* stage_name(Stage s) {
  switch (s) {
    case Stage::reset: return "reset";
    case Stage::capture: return "capture";
    case Stage::perceive: return "perceive";
    case Stage::certify: return "certify";
    case Stage::reason: return "reason";
    case Stage::detect_grasps: return "detect_grasps";
    case Stage::plan_grasp: return "plan_grasp";
    case Stage::execute_grasp: return "execute_grasp";
    case Stage::hold: return "hold";
    case Stage::propose: return "propose";
    case Stage::plan_push: return "plan_push";
    case Stage::execute_push: return "execute_push";
    case Stage::go_home: return "return";
    case Stage::done: return "done";
  }
  return "unknown";
}

EpisodeMachine::EpisodeMachine(EpisodeSystem& system, uint64_t seed, const std::string& reposer,
                               const EpisodeOptions& options)
    : system_(system),
      requested_(reposer),
      o_(options),
      reposing_(reposer != "none"),
      steps_(reposing_ ? std::max(0, options.max_steps) : 0) {
  result_.seed = seed;
  result_.reposer = reposer;
}

EpisodeResult EpisodeMachine::run() {
  Stage stage = Stage::reset;
  auto t0 = Clock::now();
  while (stage != Stage::done) {
    Next next = Stage::done;
    try {
      next = enter(stage);
    } catch (const CallFailed& e) {
      switch (e.why) {
        case CallFailed::Why::component_lost:
          next = Failure{"component_lost", std::string("lost during ") + stage_name(stage) + ": " + e.what()};
          break;
        case CallFailed::Why::timeout: next = Failure{std::string(stage_name(stage)) + "_timeout", e.what()}; break;
        case CallFailed::Why::unavailable:
          next = Failure{std::string(stage_name(stage)) + "_unavailable", e.what()};
          break;
      }
    }
    result_.stages.push_back(StageTime{stage_name(stage), std::chrono::duration<double>(Clock::now() - t0).count()});
    t0 = Clock::now();
    if (const auto* failure = std::get_if<Failure>(&next)) {
      result_.failure_reason = failure->reason;
      result_.failure_detail = failure->detail;
      break;
    }
    stage = std::get<Stage>(next);
  }
  return result_;
}

EpisodeMachine::Next EpisodeMachine::enter(Stage s) {
  switch (s) {
    case Stage::reset: return reset();
    case Stage::capture: return capture();
    case Stage::perceive: return perceive();
    case Stage::certify: return certify();
    case Stage::reason: return reason();
    case Stage::detect_grasps: return detect_grasps();
    case Stage::plan_grasp: return plan_grasp();
    case Stage::execute_grasp: return execute_grasp();
    case Stage::hold: return hold();
    case Stage::propose: return propose();
    case Stage::plan_push: return plan_push();
    case Stage::execute_push: return execute_push();
    case Stage::go_home: return go_home();
    case Stage::done: break;
  }
  return Stage::done;
}

EpisodeMachine::Next EpisodeMachine::reset() {
  const ResetReply r = system_.reset(ResetRequest{{}, result_.seed});
  if (!r.status.ok) return Failure{"reset_failed", r.status.message};
  result_.sim_end = r.sim_time;
  return Stage::capture;
}

EpisodeMachine::Next EpisodeMachine::capture() {
  CaptureReply r = system_.capture({});
  if (!r.status.ok) return Failure{"capture_failed", r.status.message};
  cloud_ = std::move(r.cloud);
  return Stage::perceive;
}

EpisodeMachine::Next EpisodeMachine::perceive() {
  PerceiveRequest request;
  request.cloud = std::move(cloud_);
  PerceiveReply r = system_.perceive(request);
  if (!r.status.ok) return Failure{"perception_failed", r.status.message};
  object_ = std::move(r.object);
  if (!seen_) {
    seen_ = true;
    first_size_ = object_.box_size;
    return Stage::certify;
  }
  // The box's axes in the first fit's order, which the goal pose refers to.
  Eigen::Vector3d size;
  object_.box_pose = to_msg(reposing::align_axes(from_msg(object_.box_pose), from_msg(object_.box_size),
                                                 from_msg(first_size_), &size));
  object_.box_size = to_msg(size);
  finish_step();
  ++step_;
  return Stage::detect_grasps;
}

EpisodeMachine::Next EpisodeMachine::certify() {
  const DetectPlanarReply r = system_.certify(DetectPlanarRequest{{}, object_});
  if (!r.status.ok) return Failure{"certify_failed", r.status.message};
  result_.certification = r.grasps.empty() ? Certification::UNGRASPABLE : Certification::GRASPABLE;
  if (!r.grasps.empty()) return Failure{"not_certified", "the planar baseline grasps it at the start"};
  return Stage::reason;
}

EpisodeMachine::Next EpisodeMachine::reason() {
  goal_ = system_.reason(ReasonRequest{{}, object_});
  result_.goal_found = goal_.goal.found;
  result_.goal_face = goal_.goal.face;
  result_.goal_pose = goal_.goal.pose;
  // The baseline grasps the object as it lies: it needs no goal.
  if (reposing_ && !goal_.goal.found) return Failure{"no_goal", goal_.status.message};
  if (reposing_) result_.initial_goal_flow = goal_flow();
  const ExecuteReply opened = open_gripper();
  if (!opened.status.ok) return Failure{"execute_failed", opened.status.message};
  arm_ = home_ = opened.final_state;
  return Stage::detect_grasps;
}

EpisodeMachine::Next EpisodeMachine::detect_grasps() {
  const Detect6DofReply r = system_.detect_grasps(Detect6DofRequest{{}, object_});
  if (!r.status.ok) return Failure{"grasp_detection_failed", r.status.message};
  grasps_ = r.grasps;
  result_.grasp_candidates = static_cast<uint32_t>(grasps_.size());
  if (!result_.steps.empty()) result_.steps.back().grasp_candidates = result_.grasp_candidates;
  if (!grasps_.empty()) return Stage::plan_grasp;
  return step_ < steps_ ? Next{Stage::propose} : out_of_steps();
}

EpisodeMachine::Next EpisodeMachine::plan_grasp() {
  grasp_plan_error_ = "every grasp there is lies where one slipped before";
  plan_ = {};  // not the last push's
  int tried = 0;
  for (const GraspPose& g : grasps_) {
    if (tried >= o_.max_grasp_attempts) break;
    const Eigen::Vector3d at = from_msg(g.tcp).translation();
    if (slipped_near(at)) continue;
    ++tried;
    ++result_.grasp_attempts;
    PlanRequest request{};
    request.start = arm_.positions;
    request.kind = PrimitiveKind::PRIMITIVE_GRASP;
    request.grasp.tcp = g.tcp;
    request.grasp.opening = std::min(o_.gripper.stroke_m, g.width + o_.grasp_opening_margin_m);
    request.world = world_of(object_);
    plan_ = system_.plan(request);
    if (plan_.status.ok) {
      planned_at_ = at;
      return Stage::execute_grasp;
    }
    grasp_plan_error_ = plan_.status.message;
  }
  // No plan for the grasps there are: re-pose further while steps remain.
  return step_ < steps_ ? Next{Stage::propose} : Next{Failure{"plan_failed", grasp_plan_error_}};
}

EpisodeMachine::Next EpisodeMachine::execute_grasp() {
  ExecuteReply last;
  widths_.clear();
  if (auto why = execute_segments(plan_.segments, last, &widths_); !why.empty()) return Failure{"execute_failed", why};
  arm_ = last.final_state;
  moment(result_.grasp_attempts > 1 ? "lift, attempt " + std::to_string(result_.grasp_attempts) : "lift");
  return Stage::hold;
}

EpisodeMachine::Next EpisodeMachine::hold() {
  ExecuteRequest still{};
  still.kind = ExecuteKind::EXECUTE_TRAJECTORY;
  TrajectoryPoint here{};
  here.time_from_start = o_.hold_s;
  here.positions = arm_.positions;
  still.trajectory.points = {here};
  still.trajectory.goal_tolerance = o_.hold_goal_tolerance_rad;
  const ExecuteReply held = execute(still);
  if (!widths_.empty()) widths_.push_back({held.min_finger_width, held.max_finger_width});
  const std::string not_held = judge_grasp(widths_, o_.grasp_judgement);
  result_.grasped = not_held.empty();
  if (result_.grasped) return Stage::done;
  if (step_ >= steps_) return Failure{"dropped", not_held};
  // It slipped: let go, look again and carry on with another grasp (the same one on a
  // box that has not moved slips again).
  ++result_.drops;
  slipped_.push_back(planned_at_);
  const ExecuteReply opened = open_gripper();
  if (!opened.status.ok) return Failure{"execute_failed", opened.status.message};
  arm_ = opened.final_state;
  return Stage::go_home;
}

EpisodeMachine::Next EpisodeMachine::propose() {
  ProposeRequest ask{};
  ask.object = object_;
  ask.goal_pose = goal_.goal.pose;
  ask.joints = arm_.positions;
  ask.step = step_;
  ask.push_speed = o_.push_speed_mps;
  ask.push_standoff = o_.push_standoff_m;
  ask.rng_seed = reposing::mix_seed(result_.seed, static_cast<uint64_t>(step_));
  proposal_ = system_.propose(ask);
  if (!proposal_.status.ok) return Failure{"reposer_failed", proposal_.status.message};
  // Whichever reposer is active answers: one of another kind than asked for (a typo,
  // or a swap not made) ends the episode rather than quietly standing in.
  if (proposal_.reposer != requested_)
    return Failure{"wrong_reposer", "asked for reposer '" + requested_ + "', but the active one is '" +
                                        proposal_.reposer + "' (" + proposal_.component +
                                        "); activate the other with `exg lifecycle swap " + proposal_.component +
                                        " <its name>`"};
  result_.reposer = proposal_.reposer;
  ReposeStep record{};
  record.component = proposal_.component;
  record.decision_time = proposal_.decision_time;
  record.rollouts = proposal_.rollouts;
  record.predicted_goal_flow = proposal_.predicted_goal_flow;
  step_record_ = record;
  if (!proposal_.found) {
    // Nothing the arm can carry out this time; the next step samples afresh.
    step_record_->outcome = "no_action";
    step_record_->detail = proposal_.status.message;
    return next_step();
  }
  step_record_->action = proposal_.action;
  return Stage::plan_push;
}

EpisodeMachine::Next EpisodeMachine::plan_push() {
  const ReposeAction& a = proposal_.action;
  PlanRequest request{};
  request.start = arm_.positions;
  request.kind = PrimitiveKind::PRIMITIVE_PUSH;
  request.push = PushPrimitive{a.contact, a.normal, a.motion, o_.push_standoff_m, o_.push_speed_mps};
  request.world = world_of(object_);
  plan_ = system_.plan(request);
  if (!plan_.status.ok) {
    // Out of the arm's reach or blocked: the box has not moved; the next step tries another.
    step_record_->outcome = "plan_failed";
    step_record_->detail = plan_.status.message;
    return next_step();
  }
  return Stage::execute_push;
}

EpisodeMachine::Next EpisodeMachine::execute_push() {
  ExecuteReply last;
  const std::string why = execute_segments(plan_.segments, last);
  step_record_->outcome = why.empty() ? "executed" : "blocked";
  step_record_->detail = why;
  // The picture is of where the push left the box, the hand still beside it.
  arm_ = last.final_state;
  moment("push, step " + std::to_string(step_ + 1) + (why.empty() ? "" : " (blocked)"));
  // Stopped early, perhaps pressing on the box: straight up before anything else.
  if (!why.empty()) arm_ = lift(o_.blocked_push_lift_m);
  return Stage::go_home;
}

EpisodeMachine::Next EpisodeMachine::go_home() {
  // Out of the cameras' view before looking again: back to where the episode began.
  PlanRequest back{};
  back.start = arm_.positions;
  back.kind = PrimitiveKind::PRIMITIVE_JOINT_GOAL;
  back.joint_goal = home_.positions;  // the box has moved: no object to avoid but what the pads may brush
  PlanReply path = system_.plan(back);
  if (!path.status.ok && path.result == PlanStatusId::PLAN_START_IN_COLLISION) {
    // Still touching a wall or the box: straight up first, then plan again.
    back.start = lift(o_.unstick_lift_m).positions;
    path = system_.plan(back);
  }
  if (!path.status.ok) return Failure{"return_failed", path.status.message};
  ExecuteReply last;
  if (auto why = execute_segments(path.segments, last); !why.empty()) return Failure{"return_failed", why};
  arm_ = last.final_state;
  return Stage::capture;
}

EpisodeMachine::Next EpisodeMachine::next_step() {
  finish_step();
  ++step_;
  return Stage::detect_grasps;
}

EpisodeMachine::Next EpisodeMachine::out_of_steps() const {
  if (!reposing_) return Failure{"no_grasp", "no 6-DoF grasp on the object as it lies"};
  return Failure{"no_grasp_after_reposing", "no graspable pose after " + std::to_string(steps_) + " re-posing steps"};
}

void EpisodeMachine::finish_step() {
  if (!step_record_) return;
  step_record_->goal_flow = goal_flow();
  result_.steps.push_back(*step_record_);
  step_record_.reset();
}

ExecuteReply EpisodeMachine::execute(const ExecuteRequest& request) {
  ExecuteReply r = system_.execute(request);
  // The sim clock at a command's end is the episode's end so far (the evaluator waits
  // for the ground truth up to it); a refused command has no state.
  const Time& t = r.final_state.header.stamp;
  if (t.sec != 0 || t.nanosec != 0) result_.sim_end = t;
  return r;
}

std::string EpisodeMachine::execute_segments(const std::vector<PlanSegment>& segments, ExecuteReply& last,
                                             std::vector<WidthSpan>* widths) {
  for (const auto& seg : segments) {
    ExecuteRequest request{};
    if (seg.is_gripper) {
      request.kind = ExecuteKind::EXECUTE_GRIPPER;
      request.gripper = {seg.gripper_width, 0};
    } else {
      request.kind = ExecuteKind::EXECUTE_TRAJECTORY;
      request.trajectory = seg.trajectory;
    }
    last = execute(request);
    // The widths from the last close on: the close's final width, then each later
    // segment's span.
    if (widths && seg.is_gripper && seg.gripper_width == 0) {
      widths->assign(1, {last.final_state.finger_width, last.final_state.finger_width});
    } else if (widths && !widths->empty()) {
      widths->push_back({last.min_finger_width, last.max_finger_width});
    }
    if (!last.status.ok) return seg.label + ": " + last.status.message;
  }
  return "";
}

ExecuteReply EpisodeMachine::open_gripper() {
  ExecuteRequest open{};
  open.kind = ExecuteKind::EXECUTE_GRIPPER;
  open.gripper = {o_.gripper.stroke_m, 0};
  return execute(open);
}

RobotState EpisodeMachine::lift(double distance_m) {
  ExecuteRequest up{};
  up.kind = ExecuteKind::EXECUTE_PUSH;
  up.push = CartesianPush{{0, 0, 1}, distance_m, o_.push_speed_mps, o_.lift_force_N};
  return execute(up).final_state;
}

double EpisodeMachine::goal_flow() const {
  const Eigen::Isometry3d pose = from_msg(object_.box_pose);
  return reposing::goal_flow(reposing::object_points(object_.completed, pose), pose, from_msg(goal_.goal.pose));
}

void EpisodeMachine::moment(const std::string& label) {
  if (arm_.header.stamp.sec == 0 && arm_.header.stamp.nanosec == 0) return;  // a refused command: no state
  Moment m;
  m.label = label;
  m.sim_time = arm_.header.stamp;
  m.arm_positions = arm_.positions;
  m.finger_width = arm_.finger_width;
  result_.moments.push_back(std::move(m));
}

bool EpisodeMachine::slipped_near(const Eigen::Vector3d& tcp) const {
  return std::any_of(slipped_.begin(), slipped_.end(),
                     [&](const Eigen::Vector3d& s) { return (s - tcp).norm() < o_.slipped_radius_m; });
}

}  // namespace exg::executive
