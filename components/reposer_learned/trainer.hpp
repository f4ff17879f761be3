// Trains the TD3 point policy in TrainEnv: one environment per core stepping in
// parallel (physics), the learner on the main thread (torch) in between. Exploration
// as HACMan: the contact point drawn from softmax(Q / T), or uniformly with
// probability epsilon, and Gaussian noise on the actor's motion; reposer_mpc's
// decisions (demonstrations) and then uniform random actions for the first steps.
// Writes a CSV line per episode and a checkpoint every so often into its directory; a
// run resumes from its last checkpoint. No DDS.
#pragma once
#include <cstdint>
#include <functional>
#include <string>

#include "components/reposer_learned/replay.hpp"
#include "components/reposer_learned/td3.hpp"
#include "components/reposer_learned/train_env.hpp"

namespace exg::reposer_learned {

struct TrainParams {
  int64_t steps = 30000;            // environment steps in all
  int envs = 0;                     // 0: one per core
  int batch = 32;
  double updates_per_step = 0.5;    // learner updates per environment step
  int64_t random_steps = 1000;      // uniform random actions before the policy acts
  // The first environment steps acted by reposer_mpc's decision instead (TrainEnv::
  // demonstration, `demo_budget_s` each on one core), kept as demonstrations for the
  // actor's TD3+BC term (td3.bc_weight); random steps, if any, come after them.
  int64_t demo_steps = 0;
  double demo_budget_s = 0.3;
  // Also learn from every push a demonstration's search rolled out (TriedStep): many
  // transitions per demonstrated step, at no extra physics, which show the critic
  // the pushes not to make as well.
  bool learn_tried = false;
  // Learner updates on what the demonstrations filled the replay with, once they are
  // done and before the policy acts (the demonstrations come slowly; updates on them
  // are cheap by comparison).
  int64_t pretrain_updates = 0;
  // The demonstrations (and their searches' trials) are the slow part of a run: a
  // fresh run writes them to `demos_out` once they are done, and one with `demos_in`
  // starts from such files in their place (their steps and seconds add up and count
  // as this run's, episodes go on after the last file's seeds; a resumed run reloads
  // them into its replay). Files made side by side should start at distinct
  // --episode-seed values, far enough apart not to share episodes.
  std::string demos_out;
  std::vector<std::string> demos_in;
  // Only transitions that ended in success — demonstrated or among the search's trials —
  // teach as demonstrations (the BC and margin terms): the demonstrator's other picks
  // are one of about ten random candidates, noisy labels.
  bool imitate_successes = false;
  double demo_share = 0;            // of each batch drawn from the demonstrations; 0: as kept
  int64_t replay = 20000;           // transitions kept
  double epsilon = 0.1;             // a uniformly drawn contact point
  double temperature = 0.05;        // of the softmax over Q when drawing the contact point
  double motion_noise = 0.2;        // standard deviation on the actor's motion
  int clear_checks = 50;            // per choice of the policy's point (see Trainer::choose)
  int64_t checkpoint_every = 2000;  // environment steps
  bool keep_checkpoints = false;    // also keep each as checkpoint-STEPS.pt
  uint64_t seed = 1;
  uint64_t episode_seed = 1000000;  // the benchmark's sampler from here (evaluation uses 0...)
  NetworkConfig network;
  Td3Params td3;
  EnvParams env;
};

// What the trainer has done so far, as written to its state file.
struct TrainState {
  int64_t steps = 0, episodes = 0, updates = 0;
  int64_t tried = 0;  // transitions from demonstrations' searches (TrainParams::learn_tried)
  uint64_t next_episode_seed = 0;
  double seconds = 0;  // of training, over all runs
};

struct EpisodeLog {
  int64_t episode = 0;
  uint64_t seed = 0;
  int steps = 0;
  bool success = false;
  double episode_return = 0, initial_flow = 0, final_flow = 0;
  int blocked = 0;
  bool off_floor = false;
};

struct TrainProgress {
  TrainState state;
  double recent_success = 0;  // share of the last 100 episodes
  double recent_return = 0;
  double critic_loss = 0, q_mean = 0;
};

// How a policy does in the training environment, acting greedily (argmax Q among the
// points whose push the hand can start), or how the demonstrator does (reposer_mpc's
// decision, as demonstrations are made) when `policy` is null: the imitation gap in
// minutes, without the whole system.
struct EnvEvaluation {
  int episodes = 0, successes = 0;
  int graspable = 0;                         // of the successes, those a fitting grasp ended
  double initial_flow = 0, final_flow = 0;  // means, m
  double blocked = 0;                        // blocked pushes per episode
};
struct EnvEvaluationOptions {
  // The policy acts at the demonstrator's point with its own motion there: how much of
  // the gap is the choice of point, how much the motion.
  bool at_demonstrated_points = false;
  // The policy's contact point drawn as in training (softmax of Q over
  // params.temperature, params.epsilon uniform, params.motion_noise on the motion)
  // instead of argmax Q.
  bool sampled = false;
};
EnvEvaluation evaluate_in_env(const Td3* policy, const TrainParams& params, uint64_t first_seed, int episodes,
                              const std::function<void(int done)>& on_episode = {},
                              const EnvEvaluationOptions& options = {});

// How closely a policy imitates demonstrations (a file --demos-out wrote, e.g. of
// seeds it was not trained on), without stepping any environment: where its argmax-Q
// point lies from the demonstrated one, and its motion there against the demonstrated.
struct ImitationEvaluation {
  int states = 0;
  double point_within_3cm = 0;     // share of states
  double median_point_error_m = 0;
  double motion_rms = 0;           // per component, in the action's [-1, 1] units
  double demo_point_rank = 0;      // median share of object points the critic scores above the demonstrated one
};
ImitationEvaluation evaluate_imitation(const Td3& policy, const std::vector<Transition>& demonstrations,
                                       int object_points);

// Whether a stored transition ended in success (TrainParams::imitate_successes): success
// and leaving the floor both end one, but leaving the floor costs at least the
// off-floor penalty and success never half of it.
bool ended_in_success(const Transition& t, const EnvParams& env);

class Trainer {
 public:
  // `dir` receives train.csv, checkpoint.pt and state.json; with `resume`, training
  // goes on from what is there. @throws std::runtime_error when resuming finds no
  // checkpoint, or a fresh run finds one (it would be overwritten).
  Trainer(const TrainParams& params, const std::string& dir, bool resume);
  ~Trainer();

  // Trains until params.steps, calling `on_progress` after each round of steps and
  // checkpointing as it goes (and at the end). `stop` is asked every round; when it
  // says so, the trainer checkpoints and returns early.
  void run(const std::function<void(const TrainProgress&)>& on_progress, const std::function<bool()>& stop = {});
  const TrainState& state() const;
  std::string checkpoint_path() const;

  // The object point and motion the policy picks for an observation: argmax Q, or
  // drawn as in training with `rng` when `explore`. With `clear`, among the points
  // whose push it passes (as reposer_learned proposes only pushes the hand can start;
  // at most `params.clear_checks` are asked, then the last drawn is taken).
  using ClearCheck = std::function<bool(int point, const std::array<float, 3>& motion)>;
  static std::pair<int, std::array<float, 3>> choose(const Td3& td3, const Observation& obs, bool explore,
                                                      const TrainParams& params, std::mt19937_64& rng,
                                                      const ClearCheck& clear = {});

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace exg::reposer_learned
