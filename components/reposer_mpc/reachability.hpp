// The reposer's checks that the arm can carry a push out: the very plan the motion
// component will make (planners' plan_push: free approach, move to contact, push,
// retreat), with a short planning budget (iterations). No DDS.
#pragma once
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "components/grasping/antipodal.hpp"
#include "components/reposer_mpc/mpc.hpp"
#include "components/reposing/reposer.hpp"
#include "planners/primitives.hpp"

namespace exg::reposer_mpc {

struct ReachOptions {
  double standoff_m = 0.05;   // as the executive asks motion for
  double speed_mps = 0.05;
  // A short search: a push the planner cannot find quickly is not worth waiting for.
  planners::PlannerOptions planner{.planner = "RRTConnect", .max_iterations = 400, .timeout_s = 10.0};
};

// A check against `world` (whose object should be the fitted box) from joints `start`.
ReachCheck push_plan_check(planners::RobotModel& robot, const planners::CollisionWorld& world,
                           const planners::Joints& start, const ReachOptions& options);

// The hand alone (closed) at the push's pre-contact pose, clear of scene and object,
// at the contact, clear of the scene with only its pads touching the object, and at
// the end of the push, clear of the scene.
ClearCheck hand_clear_check(const grasping::HandModel& hand, const planners::CollisionWorld& world,
                            double standoff_m);

// The two checks of one decision's pushes, set up from `problem`: the fitted box made
// `models`' object, the arm starting at the problem's joints, the problem's standoff
// and speed. Both refer to `models`.
struct PushChecks {
  ClearCheck clear;
  ReachCheck reachable;
};
PushChecks push_checks(grasping::GraspModels& models, const reposing::ReposeProblem& problem,
                       const planners::PlannerOptions& planner = ReachOptions{}.planner);

// The hand and the scene, several times over, each lent to one check at a time, so that
// checks that move the object (and pose the hand: its robot model) can run on several
// threads at once.
class GraspModelsPool {
 public:
  // @throws std::runtime_error when the scene cannot be loaded.
  GraspModelsPool(const planners::GripperFacts& gripper, const std::string& scene_xml, int count);
  // Runs `check` on models no other thread holds, waiting for some if all are lent.
  bool with_models(const std::function<bool(grasping::GraspModels&)>& check);

 private:
  std::vector<std::unique_ptr<grasping::GraspModels>> all_;
  std::vector<grasping::GraspModels*> free_;
  std::mutex mutex_;
  std::condition_variable returned_;
};

// Whether a grasp fits the box (of `size`) resting at a pose: the pose reasoner's test
// of a candidate pose, the antipodal sampler on the box's own surface with the hand
// checked against a world's scene and the box there. The worlds are the check's own:
// their object is moved to each pose asked about. Safe on several threads at once: with
// a pool, as many checks at a time as it holds models (one per core in MpcReposer, about
// 3.5 MB each); with one `hand` and `world`, one check at a time, so long as nothing
// else uses them meanwhile.
GraspCheck grasp_check(GraspModelsPool& pool, const Eigen::Vector3d& size, const grasping::AntipodalParams& sampler = {});
GraspCheck grasp_check(const grasping::HandModel& hand, planners::CollisionWorld& world, const Eigen::Vector3d& size,
                       const grasping::AntipodalParams& sampler = {});

}  // namespace exg::reposer_mpc
