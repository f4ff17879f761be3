// What reposer_mpc comes to believe of the physics perception cannot see (friction,
// mass), from what its own pushes did: a weight for each model of its ensemble. After
// a push, the push is replayed from where perception saw the box before it in every
// model, and each model's weight is multiplied by the likelihood of where perception
// sees the box now, given where that model left it (a Gaussian in goal flow, the mean
// distance of the box's points). The decision then searches in the likeliest model and
// ranks by the worst case of the models still plausible. No DDS.
#pragma once
#include <cstddef>
#include <vector>

#include <Eigen/Geometry>

#include "components/reposer_mpc/internal_model.hpp"
#include "components/reposer_mpc/mpc.hpp"

namespace exg::reposer_mpc {

// One push and what perception saw before and after it.
struct PushOutcome {
  ObjectView before;             // the box (pose, size, surface) as the push was chosen
  PushAction push;               // the push the arm carried out
  Eigen::Isometry3d after = Eigen::Isometry3d::Identity();  // the box fitted afterwards
  Eigen::Vector3d after_size = Eigen::Vector3d::Zero();     // its edges (axes in any order)
};

// Where each model leaves the box against where perception saw it (goal flow, m): the
// push replayed from `outcome.before` as decide() rolls one out (0.2 s to settle,
// then the push with `options`).
// @throws std::invalid_argument when `models` is empty or holds a null.
std::vector<double> replay_errors(const std::vector<const InternalModel*>& models, const PushOutcome& outcome,
                                  const RolloutOptions& options);

class PhysicsBelief {
 public:
  // `models` equally likely. `sigma_m`: the goal flow between a model's prediction and
  // perception that makes a model e^-1/2 times less likely (perception's own noise and
  // the model's other errors are in it); `floor` keeps every weight above this share so
  // one unlucky push cannot rule a model out for good.
  PhysicsBelief(std::size_t models, double sigma_m, double floor = 0.02);

  // Weighs each model by the likelihood of `errors` (replay_errors's, one per model).
  // @throws std::invalid_argument for the wrong number of errors or a negative one.
  void update(const std::vector<double>& errors);
  void reset();  // all models equally likely again (a new episode)

  const std::vector<double>& weights() const { return weights_; }  // sum to 1
  double sigma_m() const { return sigma_m_; }
  // The weights' mean of one physical value given per model (e.g. each model's friction).
  double mean(const std::vector<double>& per_model) const;
  // The models to decide with: those at least `share` as likely as the likeliest, the
  // likeliest first (decide() searches in models[0]), the rest in their own order.
  std::vector<std::size_t> plausible(double share) const;

 private:
  std::vector<double> weights_;
  double sigma_m_, floor_;
};

}  // namespace exg::reposer_mpc
