#include "components/reposer_mpc/reachability.hpp"

#include <algorithm>
#include <memory>

#include "components/pose_reasoner/pose_reasoner.hpp"

namespace exg::reposer_mpc {

ReachCheck push_plan_check(planners::RobotModel& robot, const planners::CollisionWorld& world,
                           const planners::Joints& start, const ReachOptions& o) {
  return [&robot, &world, start, o](const PushAction& a) -> std::string {
    planners::PushRequest r;
    r.contact = a.contact;
    r.normal = a.normal;
    r.motion = a.motion;
    r.standoff_m = o.standoff_m;
    r.speed_mps = o.speed_mps;
    const planners::Plan plan = planners::plan_push(robot, world, start, r, o.planner);
    return plan.ok() ? std::string() : plan.message;
  };
}

ClearCheck hand_clear_check(const grasping::HandModel& hand, const planners::CollisionWorld& world,
                            double standoff_m) {
  return [&hand, &world, standoff_m](const PushAction& a) {
    const Eigen::Isometry3d X_WT_contact = planners::push_contact_tcp(a.contact, a.motion);
    Eigen::Isometry3d X_WT_pre = X_WT_contact;
    X_WT_pre.translation() += standoff_m * a.normal.normalized();
    if (world.check_shapes(hand.at(X_WT_pre, 0.0), true).collides) return false;
    std::vector<planners::PlacedShape> at_contact = hand.at(X_WT_contact, 0.0), above;
    for (const auto& s : at_contact)
      if (!s.fingertip) above.push_back(s);
    if (world.check_shapes(at_contact, false).collides || world.check_shapes(above, true).collides) return false;
    // And at the end of the push, clear of the scene (the object has moved on by then).
    Eigen::Isometry3d X_WT_end = X_WT_contact;
    X_WT_end.translation() += a.motion;
    return !world.check_shapes(hand.at(X_WT_end, 0.0), false).collides;
  };
}

PushChecks push_checks(grasping::GraspModels& models, const reposing::ReposeProblem& problem,
                       const planners::PlannerOptions& planner) {
  models.world.set_object({problem.X_WB, problem.box_size});
  planners::Joints start;
  std::copy(problem.joints.begin(), problem.joints.end(), start.begin());
  ReachOptions reach;
  reach.standoff_m = problem.push_standoff_m;
  reach.speed_mps = problem.push_speed_mps;
  reach.planner = planner;
  return {hand_clear_check(models.hand, models.world, reach.standoff_m),
          push_plan_check(models.robot, models.world, start, reach)};
}

GraspModelsPool::GraspModelsPool(const planners::GripperFacts& gripper, const std::string& scene_xml, int count) {
  for (int i = 0; i < std::max(1, count); ++i) {
    all_.push_back(std::make_unique<grasping::GraspModels>(gripper, scene_xml));
    free_.push_back(all_.back().get());
  }
}

bool GraspModelsPool::with_models(const std::function<bool(grasping::GraspModels&)>& check) {
  grasping::GraspModels* models = nullptr;
  {
    std::unique_lock lock(mutex_);
    returned_.wait(lock, [this] { return !free_.empty(); });
    models = free_.back();
    free_.pop_back();
  }
  struct GiveBack {
    GraspModelsPool& pool;
    grasping::GraspModels* models;
    ~GiveBack() {
      {
        std::lock_guard lock(pool.mutex_);
        pool.free_.push_back(models);
      }
      pool.returned_.notify_one();
    }
  } give_back{*this, models};
  return check(*models);
}

namespace {

// The sampler's contacts on the box, once a decision: whether, not which.
std::shared_ptr<const grasping::AntipodalContacts> grasp_contacts(const Eigen::Vector3d& size,
                                                                  grasping::AntipodalParams& one) {
  one.max_grasps = 1;
  return std::make_shared<const grasping::AntipodalContacts>(pose_reasoner::box_contacts(size, one));
}

bool grasp_fits(const grasping::HandModel& hand, planners::CollisionWorld& world, const Eigen::Isometry3d& rest,
                const Eigen::Vector3d& size, const grasping::AntipodalContacts& contacts,
                const grasping::AntipodalParams& one) {
  world.set_object({rest, size});
  return !grasping::grasps_at(contacts, rest, hand, world, one).empty();
}

}  // namespace

GraspCheck grasp_check(GraspModelsPool& pool, const Eigen::Vector3d& size, const grasping::AntipodalParams& sampler) {
  grasping::AntipodalParams one = sampler;
  auto contacts = grasp_contacts(size, one);
  return [&pool, size, one, contacts](const Eigen::Isometry3d& rest) {
    return pool.with_models(
        [&](grasping::GraspModels& m) { return grasp_fits(m.hand, m.world, rest, size, *contacts, one); });
  };
}

GraspCheck grasp_check(const grasping::HandModel& hand, planners::CollisionWorld& world, const Eigen::Vector3d& size,
                       const grasping::AntipodalParams& sampler) {
  grasping::AntipodalParams one = sampler;
  auto contacts = grasp_contacts(size, one);
  auto one_at_a_time = std::make_shared<std::mutex>();
  return [&hand, &world, size, one, contacts, one_at_a_time](const Eigen::Isometry3d& rest) {
    std::lock_guard lock(*one_at_a_time);
    return grasp_fits(hand, world, rest, size, *contacts, one);
  };
}

}  // namespace exg::reposer_mpc
