// What a trained policy needs at runtime besides its network: the settings it was
// trained with (stored in its checkpoint as JSON) and how its output becomes a push.
// Shared by the reposer_learned plugin and by training; no training environment, no
// simulator in here.
#pragma once
#include <array>
#include <string>

#include "components/reposer_learned/observation.hpp"
#include "components/reposer_mpc/internal_model.hpp"

namespace exg::reposer_learned {

struct ActionScale {
  double motion_m = 0.15;  // metres per unit of each motion component
};

// The settings a checkpoint's policy was trained with.
struct PolicySettings {
  ObservationParams observation;
  ActionScale scale;
};
// The checkpoint's metadata for `settings` (JSON).
std::string policy_metadata(const PolicySettings& settings);
// @throws std::runtime_error when `metadata` is not a trainer's.
PolicySettings policy_settings(const std::string& metadata);

// The push an action stands for: the chosen object point, its normal, the scaled motion
// (its end raised where it would take the fingertips below the lowest push height).
// @throws std::out_of_range when `point` is not one of the observation's object points.
reposer_mpc::PushAction push_of(const Observation& obs, int point, const std::array<float, 3>& motion,
                                const ActionScale& scale);

}  // namespace exg::reposer_learned
