// One episode as a state machine over the system's services, without DDS:
//
//   reset -> capture -> perceive -> certify -> reason (opens the gripper) -> detect_grasps
//   detect_grasps -> plan_grasp -> execute_grasp -> hold -> done        (held)
//                                                      hold -> return   (slipped: let go, look again)
//   detect_grasps / plan_grasp -> propose -> plan_push -> execute_push -> return
//   propose / plan_push -> detect_grasps                                (no action, no plan: the next step)
//   return -> capture -> perceive -> detect_grasps                      (the next step)
//
// Each stage is one function that makes its calls and returns the next stage or a
// named failure, the first of which ends the episode with its reason. With reposer
// "none" there are no re-posing steps: the episode grasps at once, the baseline.
// Every stage is timed; a call that times out, finds no server, or is abandoned
// because a component was lost ends the episode as "<stage>_timeout",
// "<stage>_unavailable" or "component_lost".
#pragma once
#include <chrono>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include <Eigen/Core>

#include "components/executive/grasp_judgement.hpp"
#include "exg/msg/types.hpp"
#include "planners/gripper_facts.hpp"

namespace exg::executive {

struct EpisodeOptions {
  std::chrono::milliseconds service_timeout{30000};
  std::chrono::milliseconds plan_timeout{120000};
  std::chrono::milliseconds propose_timeout{60000};
  int max_grasp_attempts = 10;  // best grasps tried in turn when planning fails
  double hold_s = 1.0;          // the arm holds the lifted object still this long
  GraspJudgement grasp_judgement;  // how the finger width says the object is held
  int max_steps = 10;           // re-posing steps
  double push_speed_mps = 0.08;
  double push_standoff_m = 0.05;
  std::chrono::milliseconds restore_timeout{60000};  // for a lost component to be restored
  planners::GripperFacts gripper = planners::default_gripper();  // opened to its stroke to let go
  double grasp_opening_margin_m = 0.02;  // fingers open this much wider than the grasp, within the stroke
  double slipped_radius_m = 0.02;        // a grasp this near one that slipped is not tried again
  double hold_goal_tolerance_rad = 0.1;  // the arm holding a load sags; the hold still counts
  double unstick_lift_m = 0.08;          // straight up off what the hand touches when home cannot be planned
  double blocked_push_lift_m = 0.06;     // straight up after a push that stopped early, before going home
  // Straight up off whatever the hand presses on: the pads may be pinned on the floor
  // or the box, so the sim's usual push force limit would stop it at once.
  double lift_force_N = 500;
};

// A call the system could not answer. The machine ends the episode with it.
struct CallFailed : std::runtime_error {
  enum class Why { timeout, unavailable, component_lost };
  CallFailed(Why w, const std::string& detail) : std::runtime_error(detail), why(w) {}
  Why why;
};

// The system as an episode sees it: one call per service, each with its own timeout
// (the implementation's concern). A call answers or throws CallFailed.
class EpisodeSystem {
 public:
  virtual ~EpisodeSystem() = default;
  virtual msg::ResetReply reset(const msg::ResetRequest& request) = 0;
  virtual msg::CaptureReply capture(const msg::CaptureRequest& request) = 0;
  virtual msg::PerceiveReply perceive(const msg::PerceiveRequest& request) = 0;
  virtual msg::DetectPlanarReply certify(const msg::DetectPlanarRequest& request) = 0;   // the planar baseline
  virtual msg::ReasonReply reason(const msg::ReasonRequest& request) = 0;                // the goal pose
  virtual msg::Detect6DofReply detect_grasps(const msg::Detect6DofRequest& request) = 0;
  virtual msg::ProposeReply propose(const msg::ProposeRequest& request) = 0;             // the active reposer
  virtual msg::PlanReply plan(const msg::PlanRequest& request) = 0;
  virtual msg::ExecuteReply execute(const msg::ExecuteRequest& request) = 0;
};

enum class Stage {
  reset, capture, perceive, certify, reason, detect_grasps, plan_grasp, execute_grasp, hold,
  propose, plan_push, execute_push, go_home, done
};
// As results record it: "reset", ..., "return" for go_home.
const char* stage_name(Stage stage);

class EpisodeMachine {
 public:
  EpisodeMachine(EpisodeSystem& system, uint64_t seed, const std::string& reposer, const EpisodeOptions& options);

  // Runs the episode to its end. Never throws for an episode that fails: the result
  // says why.
  msg::EpisodeResult run();

 private:
  struct Failure {
    std::string reason, detail;
  };
  using Next = std::variant<Stage, Failure>;

  Next enter(Stage stage);  // the transition table: which function runs a stage
  Next reset();
  Next capture();
  Next perceive();
  Next certify();
  Next reason();
  Next detect_grasps();
  Next plan_grasp();
  Next execute_grasp();
  Next hold();
  Next propose();
  Next plan_push();
  Next execute_push();
  Next go_home();

  Next next_step();            // a step that moved nothing: records it, looks for grasps again
  Next out_of_steps() const;   // the failure when no grasp is left to try and no step to take
  void finish_step();  // records the step in flight, with the goal flow now

  msg::ExecuteReply execute(const msg::ExecuteRequest& request);  // every command: keeps the sim's end time
  // Runs plan segments in turn; the first that stops early ends the run and says why.
  // `widths`, when given, gets the finger widths from the last close on.
  std::string execute_segments(const std::vector<msg::PlanSegment>& segments, msg::ExecuteReply& last,
                               std::vector<WidthSpan>* widths = nullptr);
  msg::ExecuteReply open_gripper();                // to the stroke, letting go of anything
  msg::RobotState lift(double distance_m);         // straight up, off whatever the hand presses on
  double goal_flow() const;                        // of the object as last perceived
  void moment(const std::string& label);           // the arm now, and the sim clock, for the report's pictures
  bool slipped_near(const Eigen::Vector3d& tcp) const;

  EpisodeSystem& system_;
  const std::string requested_;  // the reposer asked for ("none": no re-posing)
  const EpisodeOptions o_;
  const bool reposing_;
  const int steps_;  // re-posing steps allowed
  msg::EpisodeResult result_;

  int step_ = 0;
  bool seen_ = false;  // the object was perceived once (its first fit fixes the axes' order)
  msg::PointCloud cloud_;
  msg::ObjectEstimate object_;
  msg::Vector3 first_size_{};
  msg::ReasonReply goal_;
  msg::RobotState arm_{}, home_{};
  std::vector<msg::GraspPose> grasps_;
  msg::PlanReply plan_;  // the grasp's or the push's, for the execute stage
  std::vector<WidthSpan> widths_;  // the fingers' from the grasp's close on
  std::string grasp_plan_error_;
  Eigen::Vector3d planned_at_ = Eigen::Vector3d::Zero();  // the TCP of the planned grasp
  std::vector<Eigen::Vector3d> slipped_;                   // where grasps that slipped had the TCP
  std::optional<msg::ReposeStep> step_record_;              // the re-posing step in flight
  msg::ProposeReply proposal_;
};

}  // namespace exg::executive
