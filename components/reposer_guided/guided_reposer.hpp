// reposer_guided as a reposing::Reposer: the learned policy's critic ranks the object's
// points and the actor gives each a push (reposer_learned); reposer_mpc's model rolls
// out only the best few (with its ensemble) and the best the arm can reach is the push.
// A model-checked policy, or a search that starts where the policy points. No DDS.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "components/reposer_learned/learned_reposer.hpp"
#include "components/reposer_mpc/mpc_reposer.hpp"

namespace exg::reposer_guided {

class GuidedReposer : public reposing::Reposer {
 public:
  // Both share the gripper's facts and the scene; `mpc` is the model (its params,
  // ensemble and belief as reposer_mpc's).
  // @throws std::runtime_error when the checkpoint cannot be loaded.
  GuidedReposer(std::unique_ptr<reposer_mpc::MpcReposer> mpc, const std::string& checkpoint,
                const std::string& scene_xml, const planners::GripperFacts& gripper);

  int candidates = 6;       // the critic's best points whose push the hand can start
  double spacing_m = 0.02;  // between their contacts (the best points crowd together)
  // Pushes rolled out at each of those points: the actor's motion, then tips (into the
  // face and up at `tip_angles_deg`, `tip_length_m` long) as reposer_mpc's sampler draws
  // them, which stand boxes up; each is kept only where the hand can start it. As long
  // as the widest boxes are wide: standing a box up, its far edge rises as high as the
  // box is wide (0.15 m stood up fewer thin and large boxes: README, reposer_guided).
  std::vector<double> tip_angles_deg{30, 60};
  double tip_length_m = 0.3;
  reposer_learned::LearnedReposer& policy() { return *policy_; }
  reposer_mpc::MpcReposer& model() { return *mpc_; }

  reposing::ReposeProposal propose(const reposing::ReposeProblem& problem) override;

 private:
  // The tips tried at a contact besides the actor's push (none on a top face).
  std::vector<reposing::Push> tips(const reposing::Push& at) const;
  std::unique_ptr<reposer_learned::LearnedReposer> policy_;
  std::unique_ptr<reposer_mpc::MpcReposer> mpc_;
};

}  // namespace exg::reposer_guided
