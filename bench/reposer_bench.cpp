// The model-predictive reposer against the simulator, without DDS: for each seed,
// observe (render + perception), reason the goal, decide a push, plan it, run it
// in the sim, observe again. Prints per step the goal flow predicted by the
// internal model and the one measured after the real push, the decision time and
// where prediction and outcome part. A tool to tune the internal model by; the
// benchmark figures of the whole system come from `exg eval`. With `other_timestep_s`
// every chosen push is also replayed in a model at that physics step, from the same
// perceived start, and its prediction error is reported beside the deciding model's:
// what a coarser (cheaper) step costs against the sim itself.
//   exg_bench_reposer [episodes] [steps] [budget_s] [model_timestep_s] [other_timestep_s]
//   exg_bench_reposer stiffness      how hard the arm presses past a contact
//   exg_bench_reposer push SEED cx cy cz nx ny nz mx my mz
//                                    one push (e.g. from a results file's actions) on
//                                    that episode's box, in the model and in the sim
#include <algorithm>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "components/grasping/antipodal.hpp"
#include "components/perception/perception.hpp"
#include "components/pose_reasoner/pose_reasoner.hpp"
#include "components/reposer_mpc/reachability.hpp"
#include "components/sim/cameras.hpp"
#include "components/sim/cloud.hpp"
#include "components/sim/commands.hpp"
#include "components/sim/world.hpp"
#include "tests/support/sim_plan.hpp"

using namespace exg;

namespace {

const std::string kScene = EXG_SOURCE_DIR "/models/scene.xml";
constexpr double kPushSpeed = 0.08;  // m/s, the executive's default

reposer_mpc::ObjectView view_of(const perception::ObjectEstimate& o) {
  return {o.box_pose, o.box_size, o.completed, o.completed_normals, o.floor_z};
}

// The box as perception sees it in the three cameras' render.
perception::ObjectEstimate observe(const sim::World& world, sim::DepthCameras& cams) {
  return perception::estimate_object(sim::fuse_cloud(cams.render(world.data()), {}).xyz);
}

// The box's true pose (the sim's, for judging the model against it).
Eigen::Isometry3d true_pose(const sim::World& world) {
  const auto b = world.box_truth();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(b.position[0], b.position[1], b.position[2]);
  T.linear() = Eigen::Quaterniond(b.quaternion[0], b.quaternion[1], b.quaternion[2], b.quaternion[3]).toRotationMatrix();
  return T;
}

}  // namespace

// How hard the arm presses when commanded `depth` past a contact: the pads pushed
// down onto the top of a box, and sideways into a box lying against a wall, through
// the same plans the pushes use. The internal model's hand servos should match.
int stiffness(grasping::GraspModels& models) {
  sim::World world(kScene);
  const auto spec = sim::sample_episode(3);  // against the +y wall
  for (const bool down : {true, false}) {
    for (double depth : {0.005, 0.01, 0.02, 0.04, 0.07, 0.1, 0.15}) {
      world.reset(spec);
      const auto b = world.box_truth();
      const Eigen::Vector3d centre(b.position[0], b.position[1], b.position[2]);
      Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
      pose.translation() = centre;
      pose.linear() = Eigen::Quaterniond(b.quaternion[0], b.quaternion[1], b.quaternion[2], b.quaternion[3]).toRotationMatrix();
      models.world.set_object({pose, Eigen::Vector3d(b.size[0], b.size[1], b.size[2])});
      const double half_y = std::abs(pose.linear()(1, 0)) * b.size[0] / 2 + std::abs(pose.linear()(1, 1)) * b.size[1] / 2;
      planners::PushRequest r;
      const Eigen::Vector3d out = down ? Eigen::Vector3d(0, 0, 1) : Eigen::Vector3d(0, -1, 0);
      r.contact = centre + (down ? b.size[2] / 2 : half_y) * out;
      r.normal = out;
      r.motion = -depth * out;
      r.retreat_m = 0;
      r.speed_mps = 0.08;
      const auto plan = planners::plan_push(models.robot, models.world, testing::arm_joints(world), r, {});
      const char* what = down ? "down onto the box" : "sideways, box against the wall";
      if (!plan.ok()) {
        std::printf("%s %.3f: %s\n", what, depth, plan.message.c_str());
        continue;
      }
      testing::run_segments(world, plan.segments);
      std::printf("%s, %.3f m past contact: contact force %.1f N\n", what, depth, world.robot_contact_force());
    }
  }
  return 0;
}

// Where one push leaves the box in the model (traced) and in the sim, from the episode's
// start as perception sees it: the tool for a push the model mispredicts.
int replay_push(uint64_t seed, const reposing::Push& push) {
  grasping::GraspModels models;
  sim::World world(kScene);
  sim::DepthCameras cams(world.model(), 640, 480);
  world.reset(sim::sample_episode(seed));
  const auto obj = observe(world, cams);
  auto print_pose = [](const char* what, const Eigen::Isometry3d& T) {
    const Eigen::Vector3d p = T.translation(), z = T.linear().col(2);
    std::printf("%s at %.3f %.3f %.3f, its z axis %.2f %.2f %.2f\n", what, p.x(), p.y(), p.z(), z.x(), z.y(), z.z());
  };
  print_pose("perceived", obj.box_pose);
  const auto truth = world.box_truth();
  std::printf("true size %.3f %.3f %.3f, friction %.2f, mass %.3f kg\n", truth.size[0], truth.size[1], truth.size[2],
              world.episode().friction, truth.mass);
  const reposer_mpc::InternalModel model(planners::load_scene_statics(kScene), models.hand.at(Eigen::Isometry3d::Identity(), 0.0),
                                         obj.box_size, {});
  reposer_mpc::InternalModel::Data d(model);
  d.start(obj.box_pose, 0.2);
  print_pose("model, settled,", d.box_pose());
  reposer_mpc::RolloutOptions o;
  o.speed_mps = kPushSpeed;
  o.observe_every = 100;
  o.observer = [&](double t, const Eigen::Isometry3d& T, const Eigen::Vector3d& tcp) {
    const Eigen::Vector3d p = T.translation();
    std::printf("  model t %.2f: box %.3f %.3f %.3f, z axis up %.2f; tcp %.3f %.3f %.3f\n", t, p.x(), p.y(), p.z(),
                T.linear().col(2).z(), tcp.x(), tcp.y(), tcp.z());
  };
  d.push(push, o);
  print_pose("model, after the push,", d.box_pose());
  models.world.set_object({obj.box_pose, obj.box_size});
  planners::PushRequest r{push.contact, push.normal, push.motion};
  r.speed_mps = kPushSpeed;
  const auto plan = planners::plan_push(models.robot, models.world, testing::arm_joints(world), r, {});
  if (!plan.ok()) {
    std::printf("no plan: %s\n", plan.message.c_str());
    return 1;
  }
  for (const auto& seg : plan.segments) {
    const std::string why = testing::run_segments(world, {seg});
    const Eigen::Isometry3d T = true_pose(world);
    const Eigen::Vector3d p = T.translation();
    const sim::RobotStateData state = world.robot_state();
    const double* tcp = state.ee_position;
    std::printf("  sim after %s: box %.3f %.3f %.3f, z axis up %.2f; tcp %.3f %.3f %.3f; contact force %.1f N %s\n",
                seg.label.c_str(), p.x(), p.y(), p.z(), T.linear().col(2).z(), tcp[0], tcp[1], tcp[2],
                world.robot_contact_force(), why.c_str());
  }
  return 0;
}

int main(int argc, char** argv) {
  if (argc == 12 && std::string(argv[1]) == "push") {
    double v[9];
    for (int i = 0; i < 9; ++i) v[i] = std::atof(argv[3 + i]);
    return replay_push(std::strtoull(argv[2], nullptr, 10),
                       {Eigen::Vector3d(v[0], v[1], v[2]), Eigen::Vector3d(v[3], v[4], v[5]), Eigen::Vector3d(v[6], v[7], v[8])});
  }
  if (argc > 1 && std::string(argv[1]) == "stiffness") {
    grasping::GraspModels models;
    return stiffness(models);
  }
  const int episodes = argc > 1 ? std::atoi(argv[1]) : 5;
  const int steps = argc > 2 ? std::atoi(argv[2]) : 3;
  const double budget = argc > 3 ? std::atof(argv[3]) : 1.0;
  const double timestep = argc > 4 ? std::atof(argv[4]) : 0.002;
  const double other_timestep = argc > 5 ? std::atof(argv[5]) : 0.0;
  grasping::GraspModels models;
  const auto statics = planners::load_scene_statics(kScene);
  const auto hand = models.hand.at(Eigen::Isometry3d::Identity(), 0.0);
  sim::World world(kScene);
  sim::DepthCameras cams(world.model(), 640, 480);

  // Angle of the box's thinnest axis from the vertical: 0 flat, 90 on its side.
  auto tilt_deg = [](const Eigen::Isometry3d& T, const Eigen::Vector3d& size) {
    int thin = 0;
    size.minCoeff(&thin);
    return std::acos(std::min(1.0, std::abs(T.linear().col(thin).z()))) * 180 / M_PI;
  };
  const Eigen::Vector3d z_thin(1, 1, 0);  // the sim's box: z is its thinnest edge
  std::vector<double> decision_s, flow_error, other_flow_error;
  int tilted_model = 0, tilted_real = 0, tilted_both = 0;
  for (int e = 0; e < episodes; ++e) {
    const auto spec = sim::sample_episode(static_cast<uint64_t>(e));
    world.reset(spec);
    auto obj = observe(world, cams);
    const auto goal = pose_reasoner::reason_goal(obj.box_pose, obj.box_size, models.robot, models.world, models.hand);
    std::printf("seed %d: %.3f x %.3f x %.3f, friction %.2f, %s, goal %s\n", e, spec.size[0], spec.size[1],
                spec.size[2], spec.friction, spec.placement.c_str(), goal.found ? goal.goal.face.c_str() : "none");
    if (!goal.found) continue;
    {
      const auto& g = goal.goal.pose;
      std::printf("  now at %.3f %.3f %.3f; goal at %.3f %.3f %.3f, tilt %.0f deg, %d grasps\n", obj.box_pose.translation().x(),
                  obj.box_pose.translation().y(), obj.box_pose.translation().z(), g.translation().x(), g.translation().y(),
                  g.translation().z(), tilt_deg(g, obj.box_size), goal.goal.grasps);
    }
    const Eigen::Vector3d first_size = obj.box_size;
    for (int s = 0; s < steps; ++s) {
      reposer_mpc::InternalModel model(statics, hand, obj.box_size, {}, timestep);
      reposer_mpc::MpcParams p;
      p.time_budget_s = budget;
      p.max_rollouts = 0;  // what the budget buys: the rollouts it made are printed
      p.seed = 1 + s;
      p.rollout.speed_mps = kPushSpeed;
      models.world.set_object({obj.box_pose, obj.box_size});
      const planners::Joints start = testing::arm_joints(world);
      reposer_mpc::ReachOptions reach;
      reach.speed_mps = kPushSpeed;
      const auto d = reposer_mpc::decide(model, view_of(obj), goal.goal.pose,
                                         reposer_mpc::push_plan_check(models.robot, models.world, start, reach), p,
                                         reposer_mpc::hand_clear_check(models.hand, models.world, 0.05));
      decision_s.push_back(d.seconds);
      if (!d.found) {
        std::printf("  step %d: no action (%s)\n", s, d.why_not.c_str());
        break;
      }
      double model_tilt = 0;
      {
        reposer_mpc::InternalModel::Data replay(model);
        replay.start(obj.box_pose, 0.2);
        replay.push(d.action, p.rollout);
        model_tilt = tilt_deg(replay.box_pose(), obj.box_size);
      }
      std::optional<Eigen::Isometry3d> other_rest;  // the push in the model at the other step
      if (other_timestep > 0) {
        const reposer_mpc::InternalModel other(statics, hand, obj.box_size, {}, other_timestep);
        reposer_mpc::InternalModel::Data replay(other);
        replay.start(obj.box_pose, 0.2);
        replay.push(d.action, p.rollout);
        other_rest = replay.box_pose();
      }
      const auto points_before = reposing::object_points(obj.completed, obj.box_pose);
      planners::PushRequest r;
      r.contact = d.action.contact;
      r.normal = d.action.normal;
      r.motion = d.action.motion;
      r.speed_mps = kPushSpeed;
      const auto plan = planners::plan_push(models.robot, models.world, start, r, {});
      std::string why = plan.ok() ? testing::run_segments(world, plan.segments) : "plan: " + plan.message;
      const double pushed_tilt = tilt_deg(true_pose(world), z_thin);
      if (const auto w = testing::return_home(world, models.robot, models.world); !w.empty())
        std::printf("    return: %s\n", w.c_str());
      obj = observe(world, cams);
      Eigen::Vector3d size;
      obj.box_pose = reposing::align_axes(obj.box_pose, obj.box_size, first_size, &size);
      obj.box_size = size;
      const auto pts = reposing::object_points(obj.completed, obj.box_pose);
      const Eigen::Vector3d tp = true_pose(world).translation();
      std::printf("    perceived %s size %.3f %.3f %.3f at %.3f %.3f %.3f tilt %.0f (true %.3f %.3f %.3f) residual %.4f\n",
                  obj.method.c_str(), obj.box_size.x(), obj.box_size.y(), obj.box_size.z(), obj.box_pose.translation().x(),
                  obj.box_pose.translation().y(), obj.box_pose.translation().z(), tilt_deg(obj.box_pose, obj.box_size), tp.x(), tp.y(),
                  tp.z(), obj.fit_residual_m);
      const double measured = reposing::goal_flow(pts, obj.box_pose, goal.goal.pose);
      const double true_flow = reposing::goal_flow(pts, true_pose(world), goal.goal.pose);
      // The reposer scores the goal's resting pose where the box ends up: compare like with like.
      const Eigen::Isometry3d goal_there = reposing::goal_at(goal.goal.pose, obj.box_pose);
      const double measured_flow = reposing::goal_flow(pts, obj.box_pose, goal_there);
      flow_error.push_back(std::abs(measured_flow - d.predicted_goal_flow));
      if (other_rest) {
        const double predicted = reposing::goal_flow(points_before, *other_rest, reposing::goal_at(goal.goal.pose, *other_rest));
        other_flow_error.push_back(std::abs(measured_flow - predicted));
        std::printf("    at a %.3f s step the model predicts %.3f\n", other_timestep, predicted);
      }
      const bool mt = model_tilt > 45, rt = tilt_deg(true_pose(world), z_thin) > 45;
      tilted_model += mt;
      tilted_real += rt;
      tilted_both += mt && rt;
      std::printf("  step %d: flow %.3f -> predicted %.3f, measured %.3f (truth %.3f); tilt model %.0f, after push %.0f, at rest %.0f deg; "
                  "%d rollouts (%d redrawn, %d unreachable) %.2f s; contact (%.3f %.3f %.3f) n (%.2f %.2f %.2f) motion (%.3f %.3f %.3f) %s\n",
                  s, d.goal_flow_now, d.predicted_goal_flow, measured, true_flow, model_tilt, pushed_tilt, tilt_deg(true_pose(world), z_thin), d.rollouts, d.clear_rejected, d.reach_rejected,
                  d.seconds, r.contact.x(), r.contact.y(), r.contact.z(), r.normal.x(), r.normal.y(), r.normal.z(),
                  r.motion.x(), r.motion.y(), r.motion.z(), why.c_str());
    }
  }
  std::sort(decision_s.begin(), decision_s.end());
  if (!decision_s.empty()) std::printf("decision time median %.2f s over %zu\n", decision_s[decision_s.size() / 2], decision_s.size());
  std::sort(flow_error.begin(), flow_error.end());
  if (!flow_error.empty())
    std::printf("|predicted - measured goal flow (goal where the box is)| median %.4f m, p90 %.4f m over %zu pushes; tilted > 45 deg: "
                "model %d, sim %d, both %d\n", flow_error[flow_error.size() / 2], flow_error[flow_error.size() * 9 / 10],
                flow_error.size(), tilted_model, tilted_real, tilted_both);
  std::sort(other_flow_error.begin(), other_flow_error.end());
  if (!other_flow_error.empty())
    std::printf("the same pushes in the model at a %.3f s step: median %.4f m, p90 %.4f m\n", other_timestep,
                other_flow_error[other_flow_error.size() / 2], other_flow_error[other_flow_error.size() * 9 / 10]);
}
