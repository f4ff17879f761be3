// planners/: IK, collision-free paths in the bin scene, typed failures, and a
// planned push executed in the sim.
#include <gtest/gtest.h>

#include <random>

#include <fcl/fcl.h>
#include <mujoco/mujoco.h>

#include "components/sim/commands.hpp"
#include "planners/primitives.hpp"
#include "planners/scene_statics.hpp"

namespace exg::planners {
namespace {

const std::string kRobot = std::string(EXG_SOURCE_DIR) + "/models/panda.xml";
const std::string kScene = std::string(EXG_SOURCE_DIR) + "/models/scene.xml";

Joints random_joints(const RobotModel& robot, std::mt19937_64& rng) {
  Joints q;
  for (int i = 0; i < kDof; ++i) {
    std::uniform_real_distribution<double> u(robot.lower()[i], robot.upper()[i]);
    q[i] = u(rng);
  }
  return q;
}

Joints random_valid(RobotModel& robot, const CollisionWorld& world, std::mt19937_64& rng) {
  for (int attempt = 0;; ++attempt) {
    if (attempt > 100000) throw std::runtime_error("no valid configuration found");
    const Joints q = random_joints(robot, rng);
    robot.set(q);
    // Keep the hand over the table's front half, where the planner works.
    if (robot.tcp().translation().x() < 0.2) continue;
    if (!world.check(robot, Allowed::nothing).collides) return q;
  }
}

ObjectBox box_in_bin() {
  ObjectBox b;
  b.size = {0.15, 0.12, 0.05};
  b.pose.translation() = Eigen::Vector3d(0.5, 0.0, 0.035);
  return b;
}

TEST(RobotModel, ForwardKinematicsMatchesThePandaDh) {
  RobotModel robot(kRobot);
  const auto T = robot.forward(Joints{});
  EXPECT_NEAR(T.translation().x(), 0.088, 1e-6);
  EXPECT_NEAR(T.translation().z(), 0.333 + 0.316 + 0.384 - 0.107 - 0.1034, 1e-6);
}

TEST(RobotModel, IkOfFkRoundTrips) {
  RobotModel robot(kRobot);
  std::mt19937_64 rng(3);
  int solved = 0;
  for (int k = 0; k < 50; ++k) {
    const Joints q = random_joints(robot, rng);
    const Eigen::Isometry3d T = robot.forward(q);
    IkOptions o;
    o.seed = k;
    const auto sol = robot.inverse(T, RobotModel::kHome, o);
    if (!sol) continue;
    ++solved;
    EXPECT_TRUE(robot.within_limits(*sol));
    const Eigen::Isometry3d U = robot.forward(*sol);
    EXPECT_LT((U.translation() - T.translation()).norm(), 0.001);
    EXPECT_LT(Eigen::AngleAxisd(U.linear() * T.linear().transpose()).angle(), 0.01);
  }
  EXPECT_GE(solved, 45);
}

// A plan is a function of its request: the same query gives the same path whatever
// was planned before it in the process (OMPL's generators are seeded per request), and
// it is bounded by iterations, not by the clock.
TEST(Planner, TheSameRequestGivesTheSamePathWhateverCameBefore) {
  RobotModel robot(kRobot);
  CollisionWorld world(kScene);
  world.set_object(box_in_bin());
  PlannerOptions o;
  o.timeout_s = 600;  // the safety net far off: iterations end the search
  // Queries the straight line does not solve, so OMPL's sampling decides the path.
  std::mt19937_64 rng(5);
  std::vector<std::pair<Joints, Joints>> queries;
  std::vector<JointPath> first;
  for (int k = 0; k < 300 && queries.size() < 4; ++k) {
    const Joints a = random_valid(robot, world, rng), b = random_valid(robot, world, rng);
    if (motion_valid(robot, world, a, b, robot.gripper().stroke_m, Allowed::nothing, o.check_resolution_rad)) continue;
    queries.push_back({a, b});
    first.push_back(plan_joint_path(robot, world, a, b, o));
  }
  ASSERT_EQ(queries.size(), 4u);
  for (int k = static_cast<int>(queries.size()) - 1; k >= 0; --k) {  // again, in the other order
    const auto again = plan_joint_path(robot, world, queries[k].first, queries[k].second, o);
    ASSERT_EQ(again.status, first[k].status) << again.message;
    ASSERT_EQ(again.waypoints.size(), first[k].waypoints.size());
    for (std::size_t i = 0; i < again.waypoints.size(); ++i)
      for (int j = 0; j < kDof; ++j) EXPECT_EQ(again.waypoints[i][j], first[k].waypoints[i][j]);
    std::printf("query %d: %d iterations, %.3f s\n", k, again.iterations, again.planning_time_s);
  }
  // The other planners whose every generator a request seeds (not the KPIECE family,
  // whose discretisation keeps a generator of its own, nor SBL).
  for (const char* name : {"RRT", "BiTRRT", "EST", "BiEST", "LazyPRM"}) {
    PlannerOptions p = o;
    p.planner = name;
    p.max_iterations = 300;
    const auto a = plan_joint_path(robot, world, queries[0].first, queries[0].second, p);
    plan_joint_path(robot, world, queries[1].first, queries[1].second, p);  // another plan between
    const auto b = plan_joint_path(robot, world, queries[0].first, queries[0].second, p);
    EXPECT_EQ(a.status, b.status) << name;
    EXPECT_EQ(a.waypoints, b.waypoints) << name;
  }
}

TEST(Planner, RandomPathsInTheBinSceneStayCollisionFree) {
  RobotModel robot(kRobot);
  CollisionWorld world(kScene);
  world.set_object(box_in_bin());
  // The planner checks every 0.01 rad with the robot padded by 5 mm; the padding is
  // what keeps the robot itself clear between those checks, so the dense check here
  // is of the robot as it is.
  CollisionWorld bare(kScene, 0.0);
  bare.set_object(box_in_bin());
  std::mt19937_64 rng(11);
  int planned = 0;
  for (int k = 0; k < 15; ++k) {
    const Joints a = random_valid(robot, world, rng), b = random_valid(robot, world, rng);
    PlannerOptions o;
    o.seed = k + 1;
    const auto path = plan_joint_path(robot, world, a, b, o);
    if (path.status != PlanStatus::SUCCESS) {
      EXPECT_EQ(path.status, PlanStatus::TIMEOUT) << path.message;
      continue;
    }
    ++planned;
    for (std::size_t i = 1; i < path.waypoints.size(); ++i) {
      std::string what;
      EXPECT_TRUE(motion_valid(robot, bare, path.waypoints[i - 1], path.waypoints[i], robot.gripper().stroke_m,
                               Allowed::nothing, 0.002, &what))
          << what;
    }
    const auto timed = time_parameterize(path.waypoints);
    for (std::size_t i = 1; i < timed.size(); ++i)
      for (int j = 0; j < kDof; ++j)
        EXPECT_LE(std::abs(timed[i].velocities[j]), kMaxVelocity[j] + 1e-9);
  }
  EXPECT_GE(planned, 12);
}

TEST(Planner, GoalInsideTheTableFailsFast) {
  RobotModel robot(kRobot);
  CollisionWorld world(kScene);
  // The hand 6 cm into the table, beside the bin.
  const auto ik = robot.inverse(downward_tcp(Eigen::Vector3d(0.3, 0.4, -0.06), Eigen::Vector3d::UnitX()),
                                RobotModel::kHome);
  ASSERT_TRUE(ik);
  const Joints goal = *ik;
  // Refused before any search: a search would end in TIMEOUT or a path, not this status.
  const auto path = plan_joint_path(robot, world, RobotModel::kHome, goal, {});
  EXPECT_EQ(path.status, PlanStatus::GOAL_IN_COLLISION);
  EXPECT_NE(path.message.find("table"), std::string::npos) << path.message;
  PlannerOptions bad;
  bad.planner = "Teleport";
  EXPECT_EQ(plan_joint_path(robot, world, RobotModel::kHome, RobotModel::kHome, bad).status,
            PlanStatus::INVALID_REQUEST);
}

TEST(Primitives, GraspApproachAboveABoxInTheBinClearsTheWalls) {
  RobotModel robot(kRobot);
  CollisionWorld world(kScene);
  const ObjectBox box = box_in_bin();
  world.set_object(box);
  GraspRequest g;
  // Across the box's 12 cm? No: a standing box would be grasped; here grasp its
  // 5 cm height from the side is impossible, so take the top edge region.
  g.tcp = downward_tcp(Eigen::Vector3d(0.5, 0.0, 0.06), Eigen::Vector3d(0, 1, 0));
  g.opening_m = 0.08;
  const Plan plan = plan_grasp(robot, world, RobotModel::kHome, g, {});
  ASSERT_TRUE(plan.ok()) << to_string(plan.status) << ": " << plan.message;
  ASSERT_GE(plan.segments.size(), 2u);
  const auto& to_pre = plan.segments[1];
  EXPECT_EQ(to_pre.label, "to pre-grasp");
  for (const auto& p : to_pre.points) {
    robot.set(p.positions, g.opening_m);
    const auto c = world.check(robot, Allowed::nothing);
    EXPECT_FALSE(c.collides) << c.what;
  }
  robot.set(to_pre.points.back().positions);
  EXPECT_NEAR(robot.tcp().translation().z(), 0.16, 0.002) << "pre-grasp 10 cm above the grasp";
}

TEST(CollisionWorld, ObjectAsAnOctreeOfItsCloud) {
  RobotModel robot(kRobot);
  CollisionWorld world(kScene);
  // A column of points where the home pose's hand is.
  robot.set(RobotModel::kHome);
  const Eigen::Vector3d tcp = robot.tcp().translation();
  std::vector<float> cloud;
  for (double z = tcp.z() - 0.02; z < tcp.z() + 0.05; z += 0.005)
    cloud.insert(cloud.end(), {float(tcp.x()), float(tcp.y()), float(z)});
  world.set_object_cloud(cloud, 0.01);
  const auto c = world.check(robot, Allowed::nothing);
  EXPECT_TRUE(c.collides);
  EXPECT_NE(c.what.find("object"), std::string::npos) << c.what;
  EXPECT_FALSE(world.check(robot, Allowed::object_ignored).collides);
  world.clear_object();
  EXPECT_FALSE(world.check(robot, Allowed::nothing).collides);
}

// The world skips the narrow phase where bounding boxes are apart: its answers must be
// the narrow phase's own, for turned boxes and capsules all about the bin's walls and floor.
TEST(CollisionWorld, AnswersAsTheNarrowPhaseAlone) {
  CollisionWorld world(kScene, 0.0);
  const ObjectBox object = box_in_bin();
  world.set_object(object);
  auto fcl_object = [](std::shared_ptr<fcl::CollisionGeometryd> shape, const Eigen::Isometry3d& pose) {
    fcl::Transform3d T = fcl::Transform3d::Identity();
    T.linear() = pose.linear();
    T.translation() = pose.translation();
    return fcl::CollisionObjectd(shape, T);
  };
  std::vector<fcl::CollisionObjectd> obstacles;
  for (const StaticGeom& g : load_scene_statics(kScene))
    if (g.type == mjGEOM_BOX)
      obstacles.push_back(fcl_object(std::make_shared<fcl::Boxd>(2 * g.size[0], 2 * g.size[1], 2 * g.size[2]), g.pose));
  ASSERT_GE(obstacles.size(), 5u) << "the floor and the bin's four walls";
  obstacles.push_back(fcl_object(std::make_shared<fcl::Boxd>(object.size.x(), object.size.y(), object.size.z()), object.pose));

  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> x(0.2, 0.8), y(-0.35, 0.35), z(-0.05, 0.2), half(0.005, 0.05), turn(-M_PI, M_PI);
  int hits = 0, misses = 0;
  for (int i = 0; i < 3000; ++i) {
    PlacedShape s;
    s.type = i % 2 ? mjGEOM_BOX : mjGEOM_CAPSULE;
    s.size[0] = half(rng), s.size[1] = half(rng), s.size[2] = half(rng);
    s.pose = Eigen::Translation3d(x(rng), y(rng), z(rng)) *
             Eigen::AngleAxisd(turn(rng), Eigen::Vector3d(x(rng), y(rng), z(rng)).normalized());
    const auto shape = s.type == mjGEOM_BOX
                           ? std::shared_ptr<fcl::CollisionGeometryd>(
                                 std::make_shared<fcl::Boxd>(2 * s.size[0], 2 * s.size[1], 2 * s.size[2]))
                           : std::make_shared<fcl::Capsuled>(s.size[0], 2 * s.size[1]);
    const fcl::CollisionObjectd placed = fcl_object(shape, s.pose);
    bool narrow = false;
    for (const auto& o : obstacles) {
      fcl::CollisionResultd result;
      narrow |= fcl::collide(&placed, &o, fcl::CollisionRequestd(), result) > 0;
    }
    ASSERT_EQ(world.check_shapes({s}, true).collides, narrow) << "shape " << i;
    (narrow ? hits : misses)++;
  }
  EXPECT_GT(hits, 300);
  EXPECT_GT(misses, 300);
}

TEST(Primitives, BadRequestsAreTyped) {
  RobotModel robot(kRobot);
  CollisionWorld world(kScene);
  PushRequest p;
  p.contact = {0.5, 0, 0.03};
  p.normal = {-1, 0, 0};
  p.motion = {NAN, 0, 0};
  EXPECT_EQ(plan_push(robot, world, RobotModel::kHome, p, {}).status, PlanStatus::INVALID_REQUEST);
  p.motion = {0.05, 0, 0};
  p.contact = {2.5, 0, 0.03};  // out of reach
  EXPECT_EQ(plan_push(robot, world, RobotModel::kHome, p, {}).status, PlanStatus::NO_IK);
}

TEST(Primitives, PlannedPushExecutedInTheSimMovesTheBox) {
  sim::World w(kScene);
  sim::EpisodeSpec e = sim::sample_episode(5);
  e.size[0] = 0.15, e.size[1] = 0.12, e.size[2] = 0.05, e.yaw = 0;
  e.position[0] = 0.5, e.position[1] = 0.0, e.position[2] = 0.036;
  w.reset(e);
  RobotModel robot(kRobot);
  CollisionWorld world(kScene);
  world.set_object(box_in_bin());
  PushRequest p;
  p.contact = {0.5 - 0.075, 0.0, 0.035};
  p.normal = {-1, 0, 0};
  p.motion = {0.08, 0, 0};
  Joints start;
  const auto q = w.robot_state().q;
  std::copy(q.begin(), q.end(), start.begin());
  const Plan plan = plan_push(robot, world, start, p, {});
  ASSERT_TRUE(plan.ok()) << to_string(plan.status) << ": " << plan.message;
  const double x0 = w.box_truth().position[0];
  sim::ExecOptions o;
  o.max_contact_force_N = 100;
  for (const auto& seg : plan.segments) {
    if (seg.kind == Segment::Kind::gripper) {
      ASSERT_TRUE(sim::run_gripper(w, seg.gripper_width_m, 40, o).ok);
      continue;
    }
    std::vector<sim::TrajectoryPoint> pts;
    for (const auto& tp : seg.points) {
      sim::TrajectoryPoint s;
      s.time_from_start = tp.time_from_start;
      std::copy(tp.positions.begin(), tp.positions.end(), s.positions.begin());
      std::copy(tp.velocities.begin(), tp.velocities.end(), s.velocities.begin());
      s.has_velocities = true;
      pts.push_back(s);
    }
    const auto r = sim::run_trajectory(w, pts, o);
    ASSERT_TRUE(r.ok) << seg.label << ": " << r.abort_reason;
  }
  EXPECT_GT(w.box_truth().position[0] - x0, 0.04);
}

}  // namespace
}  // namespace exg::planners
