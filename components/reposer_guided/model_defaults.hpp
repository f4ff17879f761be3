// reposer_guided's defaults for reposer_mpc's model where they differ from reposer_mpc's, and the
// size of its fallback search: one place for its component and the benches that build it.
#pragma once
#include "components/reposer_mpc/model_parameters.hpp"

namespace exg::reposer_guided {

// The ensemble re-scores the best 4 pushes in its two other models; the critic would
// rank a push that left the box where it was first again; the model's hand at twice the
// executive's speed costs no boxes on seeds 0-199 and 0.65 times the time (README,
// "reposer_guided"). Plans of two pushes once one at a time gets nowhere are
// reposer_mpc's default too. The model's hand pushes sideways no harder than the arm's
// wrist allows and carries link7: 194 of seeds 0-199 against 192 and 18 of large_boxes'
// 40 against 15, a third fewer pushes blocked (README, "Re-posing under physics it does
// not know"). Pyramidal friction cones in the model: 192 of seeds 0-199 against 194 (4
// gained, 6 lost) at a median decision of 0.223 s against 0.262 s (README, "reposer_guided").
inline constexpr reposer_mpc::ModelDefaults kModelDefaults{.robust_candidates = 4,
                                                           .skip_unmoved_repeat = true,
                                                           .rollout_speedup = 2.0,
                                                           .pusher_max_force_N = 45,
                                                           .model_wrist = true,
                                                           .friction_cone = "pyramidal"};
// Rollouts of reposer_mpc's search when none of the critic's pushes can be carried out.
inline constexpr int kFallbackRollouts = 40;

}  // namespace exg::reposer_guided
