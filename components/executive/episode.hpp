// One episode as an explicit state machine over the system's services:
//   reset -> capture -> perceive -> certify -> reason
//   -> { detect grasps -> [plan grasp -> execute -> hold -> done]
//        propose (reposer) -> plan push -> execute push -> capture -> perceive } x steps
// Every stage is timed and has a timeout; the first failing stage names the
// episode's failure reason. With reposer "none" there are no re-posing steps: the
// episode grasps at once, the baseline. Otherwise the active reposer (the one
// serving exg/reposer/propose) proposes each push.
//
// A component that the lifecycle manager reports lost cuts the attempt short: the
// call in flight is abandoned, the episode waits for the manager to restore the
// component, and runs again from its reset, once. The result is the retry's, with
// the interrupted attempt recorded in `interruptions`; a second loss, or no restore,
// ends it with reason component_lost.
#pragma once
#include <chrono>
#include <string>

#include "components/executive/grasp_judgement.hpp"
#include "components/lifecycle_manager/loss_watch.hpp"
#include "exg/msg/types.hpp"
#include "runtime/dds/service.hpp"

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
};

class EpisodeRunner {
 public:
  // `manager`: the lifecycle manager whose events say which components are lost
  // (empty: none; a lost component is then noticed only by a call's timeout).
  // `self`: this runner's own component, whose loss it cannot witness.
  EpisodeRunner(dds::Participant& participant, const std::string& manager, const std::string& self);

  // Runs episode `seed`, retried once if a component is lost. Never throws for an
  // episode that fails: the result says why.
  msg::EpisodeResult run(uint64_t seed, const std::string& reposer, const EpisodeOptions& options);

 private:
  msg::EpisodeResult attempt(uint64_t seed, const std::string& reposer, const EpisodeOptions& options);
  // A call that gives up as soon as a component is lost during the attempt.
  template <class Req, class Rep>
  Rep call(dds::Client<Req, Rep>& client, Req req, std::chrono::milliseconds timeout) {
    return client.call(std::move(req), timeout, abandon_);
  }

  std::unique_ptr<lifecycle_manager::LossWatch> watch_;
  dds::Client<msg::ResetRequest, msg::ResetReply>::Abandon abandon_;
  dds::Client<msg::ResetRequest, msg::ResetReply> reset_;
  dds::Client<msg::CaptureRequest, msg::CaptureReply> capture_;
  dds::Client<msg::PerceiveRequest, msg::PerceiveReply> perceive_;
  dds::Client<msg::DetectPlanarRequest, msg::DetectPlanarReply> planar_;
  dds::Client<msg::Detect6DofRequest, msg::Detect6DofReply> grasps_;
  dds::Client<msg::ReasonRequest, msg::ReasonReply> reason_;
  dds::Client<msg::PlanRequest, msg::PlanReply> plan_;
  dds::Client<msg::ExecuteRequest, msg::ExecuteReply> execute_;
  dds::Client<msg::ProposeRequest, msg::ProposeReply> propose_;
};

}  // namespace exg::executive
