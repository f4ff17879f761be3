#include "components/reposer_mpc/physics_belief.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

#include "components/reposing/goal_flow.hpp"

namespace exg::reposer_mpc {

std::vector<double> replay_errors(const std::vector<const InternalModel*>& models, const PushOutcome& o,
                                  const RolloutOptions& options) {
  if (models.empty() || std::find(models.begin(), models.end(), nullptr) != models.end())
    throw std::invalid_argument("replay_errors() needs at least one model and no null ones");
  // Perception fits each view afresh, axes in any order: the later box in the earlier one's.
  const Eigen::Isometry3d seen = reposing::align_axes(o.after, o.after_size, o.before.size);
  const reposing::ObjectPoints points = reposing::object_points(o.before.surface, o.before.pose);
  std::vector<double> errors;
  for (const InternalModel* m : models) {
    InternalModel::Data d(*m);
    d.start(o.before.pose, 0.2);
    d.push(o.push, options);
    errors.push_back(reposing::goal_flow(points, d.box_pose(), seen));
  }
  return errors;
}

PhysicsBelief::PhysicsBelief(std::size_t models, double sigma_m, double floor)
    : weights_(models, models ? 1.0 / static_cast<double>(models) : 0.0), sigma_m_(sigma_m), floor_(floor) {
  if (models == 0) throw std::invalid_argument("a belief needs at least one model");
  if (!(sigma_m > 0)) throw std::invalid_argument("the belief's sigma must be positive");
  if (!(floor >= 0 && floor * static_cast<double>(models) < 1))
    throw std::invalid_argument("the belief's floor must be in [0, 1/models)");
}

void PhysicsBelief::update(const std::vector<double>& errors) {
  if (errors.size() != weights_.size())
    throw std::invalid_argument("the belief has " + std::to_string(weights_.size()) + " models, got " +
                                std::to_string(errors.size()) + " errors");
  // In logs, relative to the best model, so a large error everywhere cannot underflow.
  const double best = *std::min_element(errors.begin(), errors.end());
  if (!(best >= 0)) throw std::invalid_argument("replay errors must be non-negative");
  for (std::size_t i = 0; i < errors.size(); ++i) {
    const double a = errors[i] / sigma_m_, b = best / sigma_m_;
    weights_[i] *= std::exp(-0.5 * (a * a - b * b));
  }
  const double sum = std::accumulate(weights_.begin(), weights_.end(), 0.0);
  for (double& w : weights_) w /= sum;
  // Raise those under the floor to it and take the difference from the others, in
  // proportion (again while that sinks another under it; floor * models < 1 ends it).
  std::vector<bool> held(weights_.size(), false);
  for (bool changed = true; changed;) {
    changed = false;
    double held_sum = 0, free_sum = 0;
    for (std::size_t i = 0; i < weights_.size(); ++i) {
      if (!held[i] && weights_[i] < floor_) held[i] = changed = true;
      (held[i] ? held_sum : free_sum) += held[i] ? floor_ : weights_[i];
    }
    for (std::size_t i = 0; i < weights_.size(); ++i)
      weights_[i] = held[i] ? floor_ : weights_[i] * (1 - held_sum) / free_sum;
  }
}

void PhysicsBelief::reset() { std::fill(weights_.begin(), weights_.end(), 1.0 / static_cast<double>(weights_.size())); }

double PhysicsBelief::mean(const std::vector<double>& per_model) const {
  if (per_model.size() != weights_.size()) throw std::invalid_argument("mean(): one value per model");
  return std::inner_product(weights_.begin(), weights_.end(), per_model.begin(), 0.0);
}

std::vector<std::size_t> PhysicsBelief::plausible(double share) const {
  const std::size_t best = static_cast<std::size_t>(std::max_element(weights_.begin(), weights_.end()) - weights_.begin());
  std::vector<std::size_t> out{best};
  for (std::size_t i = 0; i < weights_.size(); ++i)
    if (i != best && weights_[i] >= share * weights_[best]) out.push_back(i);
  return out;
}

}  // namespace exg::reposer_mpc
