// The one lifecycle adapter of every reposer: a component that builds its
// reposing::Reposer at configure and, while active, serves exg/reposer/propose (the
// service every reposer serves, so the lifecycle manager can swap them) by handing
// each request to it. A reposer component declares its parameters, builds its
// reposer from them (make_reposer) and hands it the live ones before each decision
// (apply_live_parameters); the rest is here.
#pragma once
#include <chrono>
#include <memory>
#include <string>

#include "components/reposing/reposer.hpp"
#include "exg/msg/types.hpp"
#include "runtime/component/component.hpp"

namespace exg::reposing {

// The request as a problem, and a proposal as the reply. @throws std::invalid_argument
// for a request the message checks refuse (exg/msg/validate.hpp's require_propose).
ReposeProblem to_problem(const msg::ProposeRequest& request);
msg::ProposeReply to_reply(const ReposeProposal& proposal, const std::string& kind, const std::string& component,
                           double decision_s);

template <class R>  // R: a Reposer
class ReposerComponent : public component::Component {
 public:
  // `kind` names the reposer in every reply ("mpc", "learned").
  ReposerComponent(const component::ComponentOptions& o, std::string kind) : Component(o), kind_(std::move(kind)) {
    serves("exg/reposer/propose");  // whichever reposer is active answers it
  }

 protected:
  using CallbackReturn = component::CallbackReturn;

  // The reposer, from the parameters. @throws std::exception: configure fails with its message.
  virtual std::unique_ptr<R> make_reposer() = 0;
  // The live parameters' values, into the reposer before each decision: a change
  // applies to the next one.
  virtual void apply_live_parameters(R&) {}

  CallbackReturn on_configure() final {
    try {
      reposer_ = make_reposer();
    } catch (const std::exception& e) {
      return fail(e.what());
    }
    return CallbackReturn::SUCCESS;
  }
  // Only the active reposer answers: the service exists while active.
  CallbackReturn on_activate() final {
    service_ = make_service<msg::ProposeRequest, msg::ProposeReply>(
        "exg/reposer/propose", [this](const msg::ProposeRequest& r) { return serve(r); });
    return CallbackReturn::SUCCESS;
  }
  CallbackReturn on_deactivate() final {
    service_.reset();
    return CallbackReturn::SUCCESS;
  }
  CallbackReturn on_cleanup() final {
    service_.reset();
    reposer_.reset();
    return CallbackReturn::SUCCESS;
  }
  CallbackReturn on_shutdown() final { return on_cleanup(); }

 private:
  msg::ProposeReply serve(const msg::ProposeRequest& r) {
    const auto start = std::chrono::steady_clock::now();
    const ReposeProblem problem = to_problem(r);
    apply_live_parameters(*reposer_);
    const ReposeProposal p = reposer_->propose(problem);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    log().info("step {}: {} ({:.2f} s){}", r.step, p.summary, seconds, p.found ? "" : ", none: " + p.why_not);
    return to_reply(p, kind_, full_name(), seconds);
  }

  std::string kind_;
  std::unique_ptr<R> reposer_;
  std::unique_ptr<dds::Service<msg::ProposeRequest, msg::ProposeReply>> service_;
};

}  // namespace exg::reposing
