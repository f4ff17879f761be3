// The headless environment reposer_learned trains in: a benchmark box (the sim's own
// episode sampler, its density and friction as sampled) in the reposer's physics
// model of the bin, pushed by the free-floating closed hand; the pose reasoner's goal;
// HACMan's observation from points drawn on the box's faces, a cheap stand-in for the
// rendered and completed cloud. An action is an object point of the observation and a
// motion in [-1, 1]^3, the same as at runtime. Reward: minus the goal flow after the
// step; an episode ends on success — the goal flow under 3 cm, or (as the executive
// grasps as soon as it can) the box where a grasp fits it — after 10 steps, or when the
// box leaves the floor. The demonstrator then searches as reposer_mpc does in the
// system, with its bonus for graspable ends. No DDS, no torch.
#pragma once
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <random>
#include <string>

#include "components/grasping/antipodal.hpp"
#include "components/pose_reasoner/pose_reasoner.hpp"
#include "components/reposer_learned/observation.hpp"
#include "components/reposer_learned/policy.hpp"
#include "components/reposer_mpc/internal_model.hpp"
#include "components/reposer_mpc/mpc.hpp"
#include "components/sim/episode.hpp"
#include "planners/gripper_facts.hpp"
#include "planners/scene_facts.hpp"

namespace exg::reposer_learned {

struct EnvParams {
  std::string scene = planners::kSceneFile;
  planners::GripperFacts gripper = planners::default_gripper();
  sim::EpisodeRanges ranges;          // the benchmark's boxes and physics
  ObservationParams observation;
  ActionScale scale;
  int surface_points = 1000;          // drawn on the box's faces per observation
  double success_flow_m = 0.03;
  int max_steps = 10;
  // End an episode, as a success, where a grasp fits the box as it rests (the
  // executive's rule: it grasps then); the demonstrator gets reposer_mpc's bonus for
  // such ends. Off: only the goal flow counts.
  bool end_when_graspable = true;
  double off_floor_penalty = 1.0;     // taken from the reward when the box leaves the floor
  double blocked_penalty = 0.02;      // when the hand cannot start the push (it would hit the scene)
  double approach_standoff_m = 0.05;  // the executive's pre-contact distance, where the hand must be clear
  reposer_mpc::RolloutOptions rollout;
  double timestep_s = 0.002;
};

struct StepResult {
  double reward = 0;
  double goal_flow = 0;  // m, after the step
  bool done = false;
  bool success = false;
  bool graspable = false;  // a grasp fits the box where it rests (EnvParams::end_when_graspable)
  std::string outcome;   // "pushed", "blocked" (the hand would hit the scene) or "off_floor"
};

// One of the pushes a demonstration's search tried from the current state, as a step
// of this environment: where the box came to rest is a next state like step's.
struct TriedStep {
  int point = 0;
  std::array<float, 3> motion{};
  StepResult result;
  std::vector<float> next;  // the observation's features at the rest
};

class TrainEnv {
 public:
  explicit TrainEnv(const EnvParams& params = {});
  ~TrainEnv();

  // Starts the episode of `seed` (the benchmark's sampler); false when the pose
  // reasoner finds no graspable goal for that box (the seed is then of no use).
  bool reset(uint64_t seed);
  const Observation& observation() const { return obs_; }
  StepResult step(int point, const std::array<float, 3>& motion);
  // Whether the hand can start the push of this action (step calls it "blocked" when
  // not): the check reposer_learned makes before it proposes a push.
  bool clear(int point, const std::array<float, 3>& motion);

  int steps() const { return steps_; }
  const sim::EpisodeSpec& episode() const { return spec_; }
  const Eigen::Isometry3d& goal() const { return goal_; }
  const Eigen::Isometry3d& pose() const { return pose_; }
  const EnvParams& params() const { return params_; }
  // reposer_mpc's decision for the box as it lies, as this environment's action: its
  // contact is one of the observation's object points (they are its surface), its
  // motion scaled into [-1, 1]^3 (`mpc`'s longest push is capped at the scale, so no
  // component is clipped). With the episode's true physics and no reach check: a
  // demonstration, not a baseline. Empty when the decision finds nothing. With `tried`,
  // also every push the search rolled out (from this same state, in this same model:
  // transitions of this environment, good and bad, the critic can learn from).
  std::optional<std::pair<int, std::array<float, 3>>> demonstration(reposer_mpc::MpcParams mpc,
                                                                    std::vector<TriedStep>* tried = nullptr);
  // The physics model of this episode's box, for demonstrations (reposer_mpc's decide).
  const reposer_mpc::InternalModel& model() const { return *model_; }
  grasping::GraspModels& grasp_models() { return models_; }
  const std::vector<planners::StaticGeom>& statics() const { return statics_; }

 private:
  void observe();
  // The observation of the box at `pose` (drawn with the episode's generator).
  Observation observation_at(const Eigen::Isometry3d& pose);
  // The step's result for the box now at `pose` (observed as `obs`) after a push
  // with `outcome` ("pushed" or "blocked"), this episode's `steps`-th.
  // `graspable`: already known (the search's), else asked where it matters.
  StepResult judge(const Eigen::Isometry3d& pose, const Observation& obs, bool blocked, int steps,
                   std::optional<bool> graspable = std::nullopt) const;
  int nearest_point(const Eigen::Vector3d& contact) const;
  bool on_floor(const Eigen::Isometry3d& pose) const;

  EnvParams params_;
  std::vector<planners::StaticGeom> statics_;
  planners::BinInside bin_;
  ScenePoints scene_;
  grasping::GraspModels models_;
  std::vector<planners::PlacedShape> hand_;
  std::unique_ptr<planners::CollisionWorld> grasp_world_;  // the grasp check's own: it moves its object
  reposer_mpc::GraspCheck graspable_;                      // for this episode's box; empty when not asked
  std::unique_ptr<reposer_mpc::InternalModel> model_;
  std::unique_ptr<reposer_mpc::InternalModel::Data> data_;
  sim::EpisodeSpec spec_;
  Eigen::Vector3d size_ = Eigen::Vector3d::Zero();
  Eigen::Isometry3d pose_ = Eigen::Isometry3d::Identity(), goal_ = Eigen::Isometry3d::Identity();
  Observation obs_;
  std::mt19937_64 rng_;
  int steps_ = 0;
};

}  // namespace exg::reposer_learned
