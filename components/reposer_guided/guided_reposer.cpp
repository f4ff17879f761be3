#include "components/reposer_guided/guided_reposer.hpp"

#include <cmath>
#include <utility>

namespace exg::reposer_guided {

GuidedReposer::GuidedReposer(std::unique_ptr<reposer_mpc::MpcReposer> mpc, const std::string& checkpoint,
                             const std::string& scene_xml, const planners::GripperFacts& gripper)
    : policy_(std::make_unique<reposer_learned::LearnedReposer>(checkpoint, scene_xml, gripper)), mpc_(std::move(mpc)) {
  mpc_->guide = [this](const reposing::ReposeProblem& problem, const reposer_mpc::ClearCheck& clear) {
    std::vector<reposing::Push> pushes;
    for (const reposing::Push& best : policy_->ranked_pushes(problem, candidates, spacing_m, clear)) {
      pushes.push_back(best);
      for (const reposing::Push& tip : tips(best))
        if (!clear || clear(tip)) pushes.push_back(tip);
    }
    return pushes;
  };
}

std::vector<reposing::Push> GuidedReposer::tips(const reposing::Push& at) const {
  Eigen::Vector3d into = -at.normal;
  into.z() = 0;
  std::vector<reposing::Push> out;
  if (into.norm() < 0.3) return out;  // a top face: nothing to tip from
  for (double deg : tip_angles_deg) {
    const double a = deg * M_PI / 180;
    reposing::Push p = at;
    p.motion = (std::cos(a) * into.normalized() + std::sin(a) * Eigen::Vector3d::UnitZ()) * tip_length_m;
    out.push_back(p);
  }
  return out;
}

reposing::ReposeProposal GuidedReposer::propose(const reposing::ReposeProblem& problem) {
  reposing::ReposeProposal out = mpc_->propose(problem);
  out.summary = "guided by the critic's best " + std::to_string(candidates) + ": " + out.summary;
  return out;
}

}  // namespace exg::reposer_guided
