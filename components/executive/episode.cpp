#include "components/executive/episode.hpp"

namespace exg::executive {

using namespace exg::msg;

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
  timeouts_ = o;
  return EpisodeMachine(*this, seed, reposer, o).run();
}

}  // namespace exg::executive
