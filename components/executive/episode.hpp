// The episode machine (episode_machine.hpp) over DDS: each of its calls is a service
// call with its timeout, abandoned as soon as the lifecycle manager reports a
// component lost.
//
// A component that the lifecycle manager reports lost cuts the attempt short: the
// call in flight is abandoned, the episode waits for the manager to restore the
// component, and runs again from its reset, once. The result is the retry's, with
// the interrupted attempt recorded in `interruptions`; a second loss, or no restore,
// ends it with reason component_lost.
#pragma once
#include <chrono>
#include <memory>
#include <string>

#include "components/executive/episode_machine.hpp"
#include "components/lifecycle_manager/loss_watch.hpp"
#include "exg/msg/types.hpp"
#include "runtime/dds/service.hpp"

namespace exg::executive {

class EpisodeRunner : private EpisodeSystem {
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

  msg::ResetReply reset(const msg::ResetRequest& r) override { return call(reset_, r, timeouts_.service_timeout); }
  msg::CaptureReply capture(const msg::CaptureRequest& r) override {
    return call(capture_, r, timeouts_.service_timeout);
  }
  msg::PerceiveReply perceive(const msg::PerceiveRequest& r) override {
    return call(perceive_, r, timeouts_.service_timeout);
  }
  msg::DetectPlanarReply certify(const msg::DetectPlanarRequest& r) override {
    return call(planar_, r, timeouts_.service_timeout);
  }
  msg::ReasonReply reason(const msg::ReasonRequest& r) override { return call(reason_, r, timeouts_.service_timeout); }
  msg::Detect6DofReply detect_grasps(const msg::Detect6DofRequest& r) override {
    return call(grasps_, r, timeouts_.service_timeout);
  }
  msg::ProposeReply propose(const msg::ProposeRequest& r) override {
    return call(propose_, r, timeouts_.propose_timeout);
  }
  msg::PlanReply plan(const msg::PlanRequest& r) override { return call(plan_, r, timeouts_.plan_timeout); }
  msg::ExecuteReply execute(const msg::ExecuteRequest& r) override {
    return call(execute_, r, timeouts_.service_timeout);
  }

  // A call that gives up as soon as a component is lost during the attempt; its
  // failures as the machine knows them.
  template <class Req, class Rep>
  Rep call(dds::Client<Req, Rep>& client, const Req& req, std::chrono::milliseconds timeout) {
    try {
      return client.call(req, timeout, abandon_);
    } catch (const dds::ServiceError& e) {
      using Kind = dds::ServiceError::Kind;
      if (e.kind() == Kind::abandoned) throw CallFailed(CallFailed::Why::component_lost, watch_->last_loss());
      throw CallFailed(e.kind() == Kind::timeout ? CallFailed::Why::timeout : CallFailed::Why::unavailable, e.what());
    }
  }

  EpisodeOptions timeouts_;  // the episode's, for the calls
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
