#include "components/reposer_learned/train_env.hpp"

#include <algorithm>
#include <limits>

#include "components/reposer_mpc/reachability.hpp"
#include "components/reposing/in_bin.hpp"
#include "planners/primitives.hpp"

namespace exg::reposer_learned {

TrainEnv::TrainEnv(const EnvParams& params)
    : params_(params),
      statics_(planners::load_scene_statics(params.scene)),
      bin_(planners::scene_facts(statics_).bin),
      scene_(sample_scene_points(statics_)),
      models_(params.gripper, params.scene),
      hand_(models_.hand.at(Eigen::Isometry3d::Identity(), 0.0)),
      grasp_world_(std::make_unique<planners::CollisionWorld>(params.scene)) {}

TrainEnv::~TrainEnv() = default;

bool TrainEnv::reset(uint64_t seed) {
  spec_ = sim::sample_episode(seed, params_.ranges, bin_);
  rng_.seed(seed);
  size_ = Eigen::Vector3d(spec_.size[0], spec_.size[1], spec_.size[2]);
  Eigen::Isometry3d start = Eigen::Isometry3d::Identity();
  start.translation() = Eigen::Vector3d(spec_.position[0], spec_.position[1], spec_.position[2]);
  start.linear() = Eigen::AngleAxisd(spec_.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  models_.world.set_object({start, size_});
  pose_reasoner::ReasonerParams reasoner;
  reasoner.bin = bin_;
  reasoner.sampler.gripper = params_.gripper;
  const auto decision = pose_reasoner::reason_goal(start, size_, models_.robot, models_.world, models_.hand, reasoner);
  if (!decision.found) return false;
  goal_ = decision.goal.pose;
  graspable_ = params_.end_when_graspable
                   ? reposer_mpc::grasp_check(models_.hand, *grasp_world_, size_, reasoner.sampler)
                   : nullptr;

  reposer_mpc::NominalPhysics physics;  // the episode's own: the training sim is randomised like the benchmark
  physics.density = spec_.density;
  physics.friction = spec_.friction;
  physics.pad_friction = params_.gripper.pad_friction;
  data_.reset();
  model_ = std::make_unique<reposer_mpc::InternalModel>(statics_, hand_, size_, physics, params_.timestep_s);
  data_ = std::make_unique<reposer_mpc::InternalModel::Data>(*model_);
  data_->start(start, 0.2);
  pose_ = data_->box_pose();
  steps_ = 0;
  observe();
  return true;
}

Observation TrainEnv::observation_at(const Eigen::Isometry3d& pose) {
  std::vector<Eigen::Vector3d> points, normals;
  box_surface(pose, size_, params_.surface_points, rng_, points, normals);
  return make_observation(points, normals, pose, goal_, scene_, params_.observation, rng_);
}

void TrainEnv::observe() { obs_ = observation_at(pose_); }

bool TrainEnv::on_floor(const Eigen::Isometry3d& pose) const {
  return reposing::rests_in_bin(pose, size_, bin_, bin_.floor_z);
}

int TrainEnv::nearest_point(const Eigen::Vector3d& contact) const {
  int point = 0;
  double nearest = std::numeric_limits<double>::infinity();
  for (int i = 0; i < obs_.object_points; ++i) {
    const double dist = (obs_.contacts[static_cast<std::size_t>(i)] - contact).squaredNorm();
    if (dist < nearest) nearest = dist, point = i;
  }
  return point;
}

std::optional<std::pair<int, std::array<float, 3>>> TrainEnv::demonstration(reposer_mpc::MpcParams mpc,
                                                                           std::vector<TriedStep>* tried) {
  if (!data_) throw std::logic_error("TrainEnv::demonstration before a successful reset");
  reposer_mpc::ObjectView view;
  view.pose = pose_;
  view.size = size_;
  view.floor_z = bin_.floor_z;
  for (int i = 0; i < obs_.object_points; ++i) {
    const auto k = static_cast<std::size_t>(i);
    for (int j = 0; j < 3; ++j) {
      view.surface.push_back(static_cast<float>(obs_.contacts[k][j]));
      view.surface_normals.push_back(static_cast<float>(obs_.normals[k][j]));
    }
  }
  mpc.max_push_m = std::min(mpc.max_push_m, params_.scale.motion_m);
  mpc.surface_points = std::max(mpc.surface_points, obs_.object_points);  // every point a candidate
  mpc.rollout = params_.rollout;
  mpc.keep_tried = tried != nullptr;
  mpc.horizon = 1;
  models_.world.set_object({pose_, size_});
  const auto clear = reposer_mpc::hand_clear_check(models_.hand, models_.world, params_.approach_standoff_m);
  const reposer_mpc::Decision d = reposer_mpc::decide(*model_, view, goal_, nullptr, mpc, clear, graspable_);
  auto scaled = [&](const Eigen::Vector3d& m) {
    std::array<float, 3> motion{};
    for (int j = 0; j < 3; ++j)
      motion[static_cast<std::size_t>(j)] = static_cast<float>(std::clamp(m[j] / params_.scale.motion_m, -1.0, 1.0));
    return motion;
  };
  if (tried) {
    for (const auto& t : d.tried) {
      const Observation next = observation_at(t.rest);
      tried->push_back({nearest_point(t.action.contact), scaled(t.action.motion), judge(t.rest, next, false, steps_ + 1, t.graspable),
                        next.features});
    }
  }
  if (!d.found) return std::nullopt;
  return std::make_pair(nearest_point(d.action.contact), scaled(d.action.motion));
}

StepResult TrainEnv::judge(const Eigen::Isometry3d& pose, const Observation& obs, bool blocked, int steps,
                           std::optional<bool> graspable) const {
  StepResult r;
  r.outcome = blocked ? "blocked" : on_floor(pose) ? "pushed" : "off_floor";
  r.goal_flow = obs.goal_flow;
  r.reward = -r.goal_flow - (r.outcome == "off_floor" ? params_.off_floor_penalty : 0.0) -
             (r.outcome == "blocked" ? params_.blocked_penalty : 0.0);
  // A blocked push leaves the box as it was, where no grasp fitted.
  r.graspable = r.outcome == "pushed" && graspable_ && (graspable ? *graspable : graspable_(pose));
  r.success = r.outcome != "off_floor" && (r.goal_flow < params_.success_flow_m || r.graspable);
  r.done = r.success || r.outcome == "off_floor" || steps >= params_.max_steps;
  return r;
}

bool TrainEnv::clear(int point, const std::array<float, 3>& motion) {
  models_.world.set_object({pose_, size_});
  return reposer_mpc::hand_clear_check(models_.hand, models_.world, params_.approach_standoff_m)(
      push_of(obs_, point, motion, params_.scale));
}

StepResult TrainEnv::step(int point, const std::array<float, 3>& motion) {
  if (!data_) throw std::logic_error("TrainEnv::step before a successful reset");
  const reposer_mpc::PushAction push = push_of(obs_, point, motion, params_.scale);
  ++steps_;
  const bool blocked = !clear(point, motion);
  if (!blocked) {
    data_->push(push, params_.rollout);
    pose_ = data_->box_pose();
  }
  observe();
  return judge(pose_, obs_, blocked, steps_);
}

}  // namespace exg::reposer_learned
