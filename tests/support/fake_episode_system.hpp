// A scripted system for the episode machine: a flat box that no planar grasp fits,
// a goal the reasoner finds, reposer "mpc" proposing a push, plans and commands that
// succeed. A test changes what it needs — the 6-DoF grasps each look finds, a reply
// refused, a call that times out — and reads back the calls made.
#pragma once
#include <cmath>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "components/executive/episode_machine.hpp"

namespace exg::testing {

class FakeEpisodeSystem : public executive::EpisodeSystem {
 public:
  using Why = executive::CallFailed::Why;

  // The grasps each look finds, in turn; the last answers every later look.
  std::deque<std::vector<msg::GraspPose>> grasps_per_look{{}};
  bool planar_grasps = false;  // the planar baseline grasps the box at the start
  bool goal_found = true;
  std::string reposer = "mpc";  // which kind the active reposer is
  bool action_found = true;
  double held_width_m = 0.05;     // the fingers after closing on the box
  int slips = 0;                  // this many grasps let the box slip out during the lift
  int grasp_plans_refused = 0;    // this many grasp plans fail first
  bool push_plans_refused = false;
  bool home_starts_in_collision = false;  // the first plan home finds the hand touching something
  std::map<std::string, std::string> refused;  // call -> the message of a reply with status not ok
  // A call that fails (times out, finds no server, or is abandoned) the n-th time it is made.
  struct Fault {
    std::string call;
    int nth = 1;
    Why why = Why::timeout;
  };
  std::optional<Fault> fault;

  std::vector<std::string> calls;  // in order
  std::vector<msg::ExecuteRequest> commands;
  std::vector<msg::PlanRequest> plans;
  std::vector<msg::ProposeRequest> proposals;

  static msg::GraspPose grasp_at(double x, double width = 0.05) {
    msg::GraspPose g{};
    g.tcp.position = {x, 0, 0.05};
    g.tcp.orientation = {0, 0, 0, 1};
    g.width = width;
    return g;
  }

  msg::ResetReply reset(const msg::ResetRequest&) override {
    enter("reset");
    msg::ResetReply r{};
    r.status = status("reset");
    r.sim_time = {0, 1};
    return r;
  }
  msg::CaptureReply capture(const msg::CaptureRequest&) override {
    enter("capture");
    msg::CaptureReply r{};
    r.status = status("capture");
    return r;
  }
  msg::PerceiveReply perceive(const msg::PerceiveRequest&) override {
    enter("perceive");
    msg::PerceiveReply r{};
    r.status = status("perceive");
    r.object.box_pose.position = {0.5, 0, 0.035};
    r.object.box_pose.orientation = {0, 0, 0, 1};
    r.object.box_size = {0.15, 0.12, 0.05};
    r.object.completed = {0.5f, 0.0f, 0.06f, 0.55f, 0.0f, 0.06f};
    return r;
  }
  msg::DetectPlanarReply certify(const msg::DetectPlanarRequest&) override {
    enter("certify");
    msg::DetectPlanarReply r{};
    r.status = status("certify");
    if (planar_grasps) r.grasps.resize(1);
    return r;
  }
  msg::ReasonReply reason(const msg::ReasonRequest&) override {
    enter("reason");
    msg::ReasonReply r{};
    r.status = status("reason");
    r.goal.found = goal_found;
    if (!goal_found) r.status = {false, "no pose of this box is graspable"};
    r.goal.face = "+x";
    r.goal.pose.position = {0.5, 0, 0.075};
    r.goal.pose.orientation = {0, std::sqrt(0.5), 0, std::sqrt(0.5)};  // on its side
    return r;
  }
  msg::Detect6DofReply detect_grasps(const msg::Detect6DofRequest&) override {
    enter("detect_grasps");
    msg::Detect6DofReply r{};
    r.status = status("detect_grasps");
    r.grasps = grasps_per_look.front();
    if (grasps_per_look.size() > 1) grasps_per_look.pop_front();
    return r;
  }
  msg::ProposeReply propose(const msg::ProposeRequest& request) override {
    enter("propose");
    proposals.push_back(request);
    msg::ProposeReply r{};
    r.status = status("propose");
    r.found = action_found;
    r.reposer = reposer;
    r.component = "reposer_" + reposer;
    r.action.contact = {0.425, 0, 0.04};
    r.action.normal = {-1, 0, 0};
    r.action.motion = {0.1, 0, 0};
    r.predicted_goal_flow = 0.01;
    return r;
  }
  msg::PlanReply plan(const msg::PlanRequest& request) override {
    enter("plan");
    plans.push_back(request);
    msg::PlanReply r{};
    r.status = status("plan");
    const auto refuse = [&](msg::PlanStatusId why, const char* message) {
      r.status = {false, message};
      r.result = why;
    };
    switch (request.kind) {
      case msg::PrimitiveKind::PRIMITIVE_GRASP:
        if (grasp_plans_refused > 0) {
          --grasp_plans_refused;
          refuse(msg::PlanStatusId::PLAN_PATH_BLOCKED, "no collision-free approach");
          break;
        }
        r.segments = {gripper("open", request.grasp.opening), trajectory("approach"), gripper("close", 0),
                      trajectory("lift")};
        break;
      case msg::PrimitiveKind::PRIMITIVE_PUSH:
        if (push_plans_refused) refuse(msg::PlanStatusId::PLAN_NO_IK, "the contact is out of reach");
        else r.segments = {trajectory("approach"), trajectory("push")};
        break;
      default:
        if (home_starts_in_collision) {
          home_starts_in_collision = false;
          refuse(msg::PlanStatusId::PLAN_START_IN_COLLISION, "start: left_pad touches bin_wall_px");
          break;
        }
        r.segments = {trajectory("home")};
    }
    return r;
  }
  msg::ExecuteReply execute(const msg::ExecuteRequest& request) override {
    enter("execute");
    commands.push_back(request);
    msg::ExecuteReply r{};
    r.status = status("execute");
    const double before = width_;
    if (request.kind == msg::ExecuteKind::EXECUTE_GRIPPER)
      width_ = request.gripper.width > 0 ? request.gripper.width : held_width_m;
    r.min_finger_width = std::min(before, width_);
    r.max_finger_width = std::max(before, width_);
    if (request.kind == msg::ExecuteKind::EXECUTE_TRAJECTORY && width_ == held_width_m && slips > 0) {
      --slips;  // the box slides out: the fingers close on nothing
      width_ = 0;
      r.min_finger_width = 0;
    }
    r.final_state.finger_width = width_;
    r.final_state.header.stamp = {static_cast<int32_t>(commands.size()), 0};
    return r;
  }

 private:
  void enter(const std::string& call) {
    calls.push_back(call);
    if (fault && fault->call == call && --fault->nth == 0) {
      const Why why = fault->why;
      fault.reset();
      throw executive::CallFailed(why, why == Why::component_lost ? "perception (process restarted)" : call + " failed");
    }
  }
  msg::ReplyStatus status(const std::string& call) const {
    const auto it = refused.find(call);
    if (it == refused.end()) return {true, ""};
    return {false, it->second};
  }
  static msg::PlanSegment gripper(const char* label, double width) {
    msg::PlanSegment s{};
    s.label = label;
    s.is_gripper = true;
    s.gripper_width = width;
    return s;
  }
  static msg::PlanSegment trajectory(const char* label) {
    msg::PlanSegment s{};
    s.label = label;
    s.trajectory.points.resize(2);
    return s;
  }

  double width_ = 0.08;
};

}  // namespace exg::testing
