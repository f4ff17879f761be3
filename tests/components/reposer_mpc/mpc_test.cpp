// The model-predictive reposer on real renders of sampled episodes: its internal
// model moves a box the way a push should, its chosen action lowers goal flow in
// that model, and a decision keeps to its time budget.
#include "components/reposer_mpc/mpc.hpp"
#include "components/reposer_mpc/mpc_reposer.hpp"
#include "components/reposer_mpc/physics_belief.hpp"
#include "components/reposer_mpc/reachability.hpp"

#include <gtest/gtest.h>
#include <mujoco/mjxmacro.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <thread>

#include "components/grasping/antipodal.hpp"
#include "components/perception/perception.hpp"
#include "components/pose_reasoner/pose_reasoner.hpp"
#include "components/sim/cameras.hpp"
#include "components/sim/cloud.hpp"
#include "components/sim/episode.hpp"
#include "components/sim/world.hpp"
#include "tests/support/observe.hpp"
#include "tests/support/sim_plan.hpp"

namespace exg::reposer_mpc {
namespace {

const std::string kScene = EXG_SOURCE_DIR "/models/scene.xml";

struct Fixture {
  grasping::GraspModels models;
  std::vector<StaticGeom> statics = planners::load_scene_statics(kScene);
  std::vector<planners::PlacedShape> hand = models.hand.at(Eigen::Isometry3d::Identity(), 0.0);
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

// The object of episode `seed` as perception sees it, and the pose reasoner's goal.
struct Seen {
  ObjectView view;
  Eigen::Isometry3d goal = Eigen::Isometry3d::Identity();
};

Seen observe(uint64_t seed) {
  const auto [obj, d] = testing::observe_episode(seed, fixture().models);
  EXPECT_TRUE(d.found);
  return {{obj.box_pose, obj.box_size, obj.completed, obj.completed_normals, obj.floor_z}, d.goal.pose};
}

TEST(InternalModel, APushSlidesTheBoxAlong) {
  auto& f = fixture();
  const Eigen::Vector3d size(0.16, 0.12, 0.05);
  InternalModel model(f.statics, f.hand, size, {});
  InternalModel::Data d(model);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(0.45, 0.0, 0.01 + 0.025);
  d.start(pose, 0.2);
  const Eigen::Vector3d before = d.box_pose().translation();
  EXPECT_NEAR(before.z(), 0.035, 0.002) << "the box rests on the bin floor";
  // Push the -x face at mid height 10 cm along +x.
  PushAction a;
  a.contact = Eigen::Vector3d(0.45 - 0.08, 0.0, 0.035);
  a.normal = -Eigen::Vector3d::UnitX();
  a.motion = Eigen::Vector3d(0.10, 0, 0);
  d.push(a, {});
  const Eigen::Vector3d after = d.box_pose().translation();
  EXPECT_GT(after.x() - before.x(), 0.06) << "pushed along";
  EXPECT_LT(after.x() - before.x(), 0.11);
  EXPECT_NEAR(after.y(), before.y(), 0.02);
  EXPECT_NEAR(after.z(), before.z(), 0.003) << "still flat";
}

// A 16 x 12 x 5 cm box against the +y wall, and a push straight into the wall.
struct AgainstTheWall {
  Eigen::Vector3d size{0.16, 0.12, 0.05};
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  PushAction into_wall;
};

AgainstTheWall box_against_the_wall() {
  AgainstTheWall w;
  w.pose.translation() = Eigen::Vector3d(0.5, 0.26 - w.size.y() / 2, 0.01 + w.size.z() / 2);
  w.into_wall.contact = Eigen::Vector3d(0.5, 0.26 - w.size.y(), 0.035);
  w.into_wall.normal = -Eigen::Vector3d::UnitY();
  w.into_wall.motion = Eigen::Vector3d(0, 0.10, 0);
  return w;
}

// The arm gives up a push that presses too hard (the sim's force limit) or falls behind
// (a stall): the model's hand gives up the same way, so a push straight into a box
// held by the wall is predicted blocked and leaves it where it was.
TEST(InternalModel, TheHandGivesUpOnABoxHeldByAWallAsTheArmDoes) {
  auto& f = fixture();
  const auto [size, pose, into_wall] = box_against_the_wall();
  InternalModel model(f.statics, f.hand, size, {});
  InternalModel::Data d(model);
  RolloutOptions as_the_arm;
  as_the_arm.give_up_force_N = 40;
  as_the_arm.give_up_lag_m = 0.04;
  d.start(pose, 0.2);
  const Eigen::Vector3d before = d.box_pose().translation();
  EXPECT_TRUE(d.push(into_wall, as_the_arm)) << "the arm would report this push blocked";
  // Nowhere near the 10 cm asked (it springs back a little off the wall as the hand lifts).
  EXPECT_LT((d.box_pose().translation() - before).norm(), 0.03);
  // Told never to give up (the default), the model's hand presses on through the whole push.
  d.start(pose, 0.2);
  EXPECT_FALSE(d.push(into_wall, {}));
  // Along the wall the same box slides, and the push goes through.
  PushAction along = into_wall;
  along.contact = Eigen::Vector3d(0.5 - size.x() / 2, 0.26 - size.y() + 0.02, 0.035);  // the hand clear of the wall
  along.normal = -Eigen::Vector3d::UnitX();
  along.motion = Eigen::Vector3d(0.08, 0, 0);
  d.start(pose, 0.2);
  EXPECT_FALSE(d.push(along, as_the_arm));
  EXPECT_GT(d.box_pose().translation().x() - before.x(), 0.04);
}

// The arm's wrist stalls at 40-60 N sideways (joint 6 at its torque limit): a model hand
// held to pusher_max_force_N presses a box into a wall no harder than that, where an
// unlimited one presses ever harder as it falls behind.
TEST(InternalModel, TheHandPushesSidewaysNoHarderThanItsLimit) {
  auto& f = fixture();
  const auto [size, pose, into_wall] = box_against_the_wall();
  auto hardest_press = [&](double limit_N) {
    NominalPhysics physics;
    physics.pusher_max_force_N = limit_N;
    InternalModel model(f.statics, f.hand, size, physics);
    InternalModel::Data d(model);
    double most = 0;
    RolloutOptions o;
    o.observe_every = 1;
    o.observer = [&](double, const Eigen::Isometry3d&, const Eigen::Vector3d&) {
      most = std::max(most, d.hand_contact_force());
    };
    d.start(pose, 0.2);
    d.push(into_wall, o);
    return most;
  };
  EXPECT_LT(hardest_press(45), 45 * 1.15);
  EXPECT_GT(hardest_press(0), 80) << "1200 N/m, 10 cm into the wall";
}

// The names of the arrays, options and statistics in which two models of the same
// sizes differ.
std::vector<std::string> differences(const mjModel* a, const mjModel* b) {
  std::vector<std::string> out;
  if (std::memcmp(&a->opt, &b->opt, sizeof a->opt) != 0) out.push_back("opt");
  if (std::memcmp(&a->stat, &b->stat, sizeof a->stat) != 0) out.push_back("stat");
  MJMODEL_POINTERS_PREAMBLE(a)
#define X(type, name, rows, cols)                                                                  \
  if (std::memcmp(a->name, b->name, sizeof(type) * static_cast<std::size_t>(a->rows) * (cols)) != 0) \
    out.push_back(#name);
  MJMODEL_POINTERS
#undef X
  return out;
}

TEST(InternalModel, ALikeModelIsTheOneItsPhysicsCompileTo) {
  auto& f = fixture();
  NominalPhysics nominal, other;
  nominal.pusher_max_force_N = 45;
  other = nominal;
  other.friction = 0.3172;
  other.density = 61.2345678912;  // more digits than the XML keeps
  // The box's edges in every order: the compiler turns a body's inertia to its principal
  // axes. A copy keeps its model's friction cone, as reposer_guided's pyramidal ensemble does.
  for (const mjtCone cone : {mjCONE_ELLIPTIC, mjCONE_PYRAMIDAL})
    for (const Eigen::Vector3d& size : {Eigen::Vector3d(0.2137, 0.1291, 0.0433), Eigen::Vector3d(0.1291, 0.2137, 0.0433),
                                       Eigen::Vector3d(0.0433, 0.1291, 0.2137), Eigen::Vector3d(0.25, 0.25, 0.03)}) {
      const InternalModel model(f.statics, f.hand, size, nominal, 0.002, cone),
          compiled(f.statics, f.hand, size, other, 0.002, cone);
      const InternalModel like(model, other);
      EXPECT_EQ(differences(like.mj(), compiled.mj()), std::vector<std::string>{}) << size.transpose() << " " << cone_name(cone);
      EXPECT_FALSE(differences(like.mj(), model.mj()).empty()) << "the other physics is another model";
    }
  NominalPhysics stiffer = nominal;
  stiffer.pusher_stiffness *= 2;
  const InternalModel model(f.statics, f.hand, Eigen::Vector3d(0.2, 0.1, 0.05), nominal);
  EXPECT_THROW(InternalModel(model, stiffer), std::invalid_argument) << "only friction and density are changed";
  NominalPhysics weightless = nominal;
  weightless.density = 0;
  EXPECT_THROW(InternalModel(model, weightless), std::invalid_argument) << "as compiling it refuses";
}

// A data started as another one of the same model, and one reset from the pool of
// freed data, roll a push out as the data that settled the box does, to the bit.
TEST(InternalModel, ADataStartedAsAnotherOrReusedRollsOutAsItWould) {
  auto& f = fixture();
  const Eigen::Vector3d size(0.20, 0.14, 0.04);
  const InternalModel model(f.statics, f.hand, size, {}), other(f.statics, f.hand, size, {});
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(0.5, 0.0, 0.01 + size.z() / 2);
  const PushAction tip{.contact = pose * Eigen::Vector3d(-size.x() / 2, 0, -size.z() / 4),
                       .normal = -Eigen::Vector3d::UnitX(), .motion = {0.10, 0, 0.10}};
  RolloutOptions o;
  o.speed_mps = 0.16;
  auto rolled = [&](InternalModel::Data& d) {
    d.restore();
    d.push(tip, o);
    return d.box_pose().matrix();
  };
  InternalModel::Data settled(model);
  settled.start(pose, 0.2);
  settled.save();
  InternalModel::Data started_as(model);
  started_as.start_as(settled);
  { InternalModel::Data freed(model); }  // back to the pool, and out again below
  InternalModel::Data reused(model);
  reused.start(pose, 0.2);
  reused.save();
  const Eigen::Matrix4d expected = rolled(settled);
  EXPECT_NE(expected, pose.matrix()) << "the push moved the box";
  EXPECT_EQ(rolled(started_as), expected);
  EXPECT_EQ(rolled(reused), expected);
  InternalModel::Data elsewhere(other);
  EXPECT_THROW(elsewhere.start_as(settled), std::logic_error) << "another model's state";
}

// The model has room for kMaxContacts contacts a step (MuJoCo drops the rest): the
// largest box the variations make, pressed into the bin's corner, tipped against the
// wall and pressed from above, stays well inside it, whichever cone prices them.
void box_pressed_into_a_corner_fits(mjtCone cone) {
  auto& f = fixture();
  const Eigen::Vector3d size(0.30, 0.25, 0.06);
  InternalModel model(f.statics, f.hand, size, {}, 0.002, cone);
  InternalModel::Data d(model);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(0.715 - size.x() / 2, 0.26 - size.y() / 2, 0.01 + size.z() / 2);
  const double x0 = pose.translation().x() - size.x() / 2, top = 0.01 + size.z();
  PushAction into_corner{.contact = {x0, pose.translation().y(), 0.01 + size.z() / 2},
                         .normal = -Eigen::Vector3d::UnitX(), .motion = {0.05, 0.02, 0}};
  PushAction tip_up = into_corner;
  tip_up.contact.z() = 0.015;
  tip_up.motion = {0.05, 0, 0.10};
  PushAction press{.contact = {0.70, 0.25, top}, .normal = Eigen::Vector3d::UnitZ(), .motion = {0, 0, -0.02}};
  for (const PushAction& a : {into_corner, tip_up, press}) {
    d.start(pose, 0.2);
    d.push(a, {});
  }
  EXPECT_GT(d.most_contacts(), 4) << "the box touched the floor and walls";
  EXPECT_LT(d.most_contacts(), InternalModel::kMaxContacts / 2);
  EXPECT_LT(d.most_stack(), InternalModel::kStack / 4);
}

TEST(InternalModel, NamesItsFrictionConesAsMjcfDoes) {
  for (const mjtCone cone : {mjCONE_ELLIPTIC, mjCONE_PYRAMIDAL}) EXPECT_EQ(cone_named(cone_name(cone)), cone);
  EXPECT_STREQ(cone_name(mjCONE_PYRAMIDAL), "pyramidal");
  EXPECT_THROW(cone_named("Pyramidal"), std::invalid_argument);
  EXPECT_THROW(cone_name(static_cast<mjtCone>(7)), std::invalid_argument);
}

TEST(InternalModel, HasRoomForEveryContactOfALargeBoxPressedIntoACorner) {
  for (const mjtCone cone : {mjCONE_ELLIPTIC, mjCONE_PYRAMIDAL}) {
    SCOPED_TRACE(cone_name(cone));
    box_pressed_into_a_corner_fits(cone);
  }
}

TEST(Mpc, RobustCostIsTheQuantileOfTheEnsemblesCosts) {
  EXPECT_EQ(robust_cost({0.1, 0.3, 0.2}, 1.0), 0.3);
  EXPECT_EQ(robust_cost({0.1, 0.3, 0.2}, 0.0), 0.1);
  EXPECT_EQ(robust_cost({0.1, 0.3, 0.2}, 0.5), 0.2);
  EXPECT_EQ(robust_cost({0.1, 0.3, 0.2, 0.4}, 0.5), 0.3) << "between two, the one above";
  EXPECT_EQ(robust_cost({0.7}, 0.2), 0.7);
  EXPECT_THROW(robust_cost({}, 1.0), std::invalid_argument);
  EXPECT_THROW(robust_cost({0.1}, 1.5), std::invalid_argument);
}

// A box of `size` lying flat against the +y wall, its top and bottom faces as points.
ObjectView box_at_the_wall(const Eigen::Vector3d& size) {
  ObjectView box;
  box.pose.translation() = Eigen::Vector3d(0.5, 0.26 - size.y() / 2, 0.01 + size.z() / 2);
  box.size = size;
  for (int i = -1; i <= 1; ++i)
    for (int j = -1; j <= 1; ++j)
      for (int k = -1; k <= 1; k += 2) {
        const Eigen::Vector3d pt = box.pose * Eigen::Vector3d(i * size.x() / 2, j * size.y() / 2, k * size.z() / 2);
        box.surface.insert(box.surface.end(), {float(pt.x()), float(pt.y()), float(pt.z())});
        box.surface_normals.insert(box.surface_normals.end(), {0.f, 0.f, float(k)});
      }
  return box;
}

// A plan's second push goes where the box went: from where the model left it (turned
// and a little tilted) to where perception sees it, 2 cm along and turned 10 degrees
// more, whether perception fits the box turned a half about its height, or a quarter
// and a half (its x and y edges swapped).
TEST(MpcReposer, APlansSecondPushMovesWithTheBox) {
  const Eigen::Vector3d size(0.24, 0.14, 0.03);
  Eigen::Isometry3d from = box_at_the_wall(size).pose;
  from.linear() = (Eigen::AngleAxisd(30 * M_PI / 180, Eigen::Vector3d::UnitZ()) *
                   Eigen::AngleAxisd(5 * M_PI / 180, Eigen::Vector3d::UnitX()))
                      .toRotationMatrix();
  const PushAction push{from * Eigen::Vector3d(-0.12, 0.02, -0.005), from.linear() * -Eigen::Vector3d::UnitX(),
                        Eigen::Vector3d(0.10, 0.0, 0.05)};
  const Eigen::AngleAxisd turn(10 * M_PI / 180, Eigen::Vector3d::UnitZ());
  Eigen::Isometry3d went = from;
  went.linear() = turn * from.linear();
  went.translation() += Eigen::Vector3d(0.02, -0.01, 0);
  const Eigen::Isometry3d moved = went * from.inverse();
  const ObjectView there = box_at_the_wall(size);  // its points, moved as the box went
  std::vector<float> surface;
  for (std::size_t i = 0; i + 2 < there.surface.size(); i += 3) {
    const Eigen::Vector3d p = went * there.pose.inverse() *
                              Eigen::Vector3d(there.surface[i], there.surface[i + 1], there.surface[i + 2]);
    surface.insert(surface.end(), {float(p.x()), float(p.y()), float(p.z())});
  }
  for (const double quarters : {2.0, 3.0}) {
    reposing::ReposeProblem seen;
    seen.X_WB = went * Eigen::AngleAxisd(quarters * M_PI / 2, Eigen::Vector3d::UnitZ());
    seen.box_size = quarters == 2 ? size : Eigen::Vector3d(size.y(), size.x(), size.z());
    seen.surface = surface;
    const PushAction carried = carry_over(push, from, size, seen);
    EXPECT_LT((carried.contact - moved * push.contact).norm(), 1e-6) << quarters << " quarters";
    EXPECT_LT((carried.normal - moved.linear() * push.normal).norm(), 1e-6) << quarters << " quarters";
    EXPECT_LT((carried.motion - turn * push.motion).norm(), 1e-6) << quarters << " quarters";
  }
}

// What the ensemble is for: a tilt against the wall that a short push completes only
// where the floor grips (the box slides back at low friction) and a longer one
// completes at either friction. The high-friction model alone cannot tell them apart;
// the ensemble's worst case ranks the short push below the long one.
TEST(Mpc, TheEnsembleRanksAPushThatWorksOnlyAtHighFrictionBelowOneThatWorksAtAll) {
  auto& f = fixture();
  const Eigen::Vector3d size(0.16, 0.12, 0.05);
  NominalPhysics slippery, grippy;
  slippery.friction = 0.35;
  grippy.friction = 0.75;
  const InternalModel high(f.statics, f.hand, size, grippy), low(f.statics, f.hand, size, slippery);
  const ObjectView box = box_at_the_wall(size);
  // Stood on its +y side against the wall.
  Eigen::Isometry3d goal(Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitX()));
  goal.translation() = Eigen::Vector3d(0.5, 0.26 - size.z() / 2, 0.01 + size.y() / 2);
  // Low on the -y face, towards the wall and steeply up.
  auto tilt = [&](double length) {
    PushAction a;
    a.contact = Eigen::Vector3d(0.5, 0.26 - size.y(), 0.02);
    a.normal = -Eigen::Vector3d::UnitY();
    a.motion = Eigen::Vector3d(0, std::cos(65 * M_PI / 180), std::sin(65 * M_PI / 180)) * length;
    return a;
  };
  const MpcParams p;  // the worst case
  const PushScore grippy_only = score_push({&high, &low}, box, goal, tilt(0.08), p);
  const PushScore always = score_push({&high, &low}, box, goal, tilt(0.18), p);
  EXPECT_LT(grippy_only.costs[0], 0.01) << "the short push stands the box up where the floor grips";
  EXPECT_LT(always.costs[0], 0.01);
  EXPECT_GT(grippy_only.costs[1], 0.04) << "and not where it is slippery";
  EXPECT_LT(always.costs[1], 0.01);
  EXPECT_GT(grippy_only.robust, always.robust + 0.03);
}

// A box pushed out over a wall lands on the table, a centimetre below the bin's floor:
// within the tolerance of "on the floor", but out of the bin, where perception no
// longer looks. The same push costs goal flow in the bin and more than any pose in it
// on the table.
TEST(Mpc, ARollOutThatEndsOutOfTheBinCostsMoreThanAnyInIt) {
  auto& f = fixture();
  const Eigen::Vector3d size(0.16, 0.12, 0.03);
  const InternalModel model(f.statics, f.hand, size, {});
  auto lying_at = [&](const Eigen::Vector3d& centre) {
    ObjectView box;
    box.pose.translation() = centre;
    box.size = size;
    for (int k = -1; k <= 1; k += 2) {  // its top and bottom centres
      const Eigen::Vector3d pt = centre + Eigen::Vector3d(0, 0, k * size.z() / 2);
      box.surface.insert(box.surface.end(), {float(pt.x()), float(pt.y()), float(pt.z())});
      box.surface_normals.insert(box.surface_normals.end(), {0.f, 0.f, float(k)});
    }
    return box;
  };
  const ObjectView in_bin = lying_at({0.5, 0.0, 0.01 + size.z() / 2});
  const ObjectView on_table = lying_at({0.5, 0.45, size.z() / 2});  // beyond the +y wall, floor_z still the bin's
  auto nudge = [&](const ObjectView& box) {  // 3 cm along x, low on its -x side
    PushAction a;
    a.contact = box.pose.translation() + Eigen::Vector3d(-size.x() / 2, 0, -0.005);
    a.normal = -Eigen::Vector3d::UnitX();
    a.motion = Eigen::Vector3d(0.03, 0, 0);
    return a;
  };
  MpcParams p;
  p.graspable_bonus_m = 0;
  const double in = score_push({&model}, in_bin, in_bin.pose, nudge(in_bin), p).robust;
  const double out = score_push({&model}, on_table, on_table.pose, nudge(on_table), p).robust;
  EXPECT_LT(in, 0.2) << "it stays where it lies, in the bin";
  EXPECT_GT(out, 1.0) << "on the table, out of the bin";
}

// The belief's arithmetic: likelier models for smaller replay errors, never below the
// floor, and the likeliest first among the plausible.
TEST(PhysicsBelief, WeighsModelsByTheirReplayErrors) {
  PhysicsBelief b(3, 0.02, 0.02);
  EXPECT_NEAR(b.mean({0.55, 0.35, 0.75}), 0.55, 1e-12) << "all alike at first";
  b.update({0.03, 0.01, 0.08});
  EXPECT_GT(b.weights()[1], b.weights()[0]);
  EXPECT_GT(b.weights()[0], b.weights()[2]);
  EXPECT_NEAR(b.weights()[2], 0.02, 1e-9) << "held at the floor";
  EXPECT_NEAR(b.weights()[0] + b.weights()[1] + b.weights()[2], 1.0, 1e-12);
  EXPECT_EQ(b.plausible(0.1), (std::vector<std::size_t>{1, 0}));
  EXPECT_EQ(b.plausible(0.0), (std::vector<std::size_t>{1, 0, 2}));
  b.reset();
  EXPECT_EQ(b.plausible(0.5), (std::vector<std::size_t>{0, 1, 2}));
  EXPECT_THROW(b.update({0.01}), std::invalid_argument);
  EXPECT_THROW(PhysicsBelief(3, 0.0), std::invalid_argument);
}

// The test: the belief over the ensemble (reposer_mpc's default models, frictions
// 0.55, 0.35 and 0.75) moves towards the sim's friction after pushes. The "world" is the
// model at the physics of a seeded episode (its friction and density; the sim's own arm
// cannot be pushed without the whole system), the box the wall case of the ensemble's test,
// where a short steep tilt stands the box up only where the floor grips.
TEST(PhysicsBelief, MovesTowardsTheSimsFrictionAfterPushes) {
  auto& f = fixture();
  const Eigen::Vector3d size(0.16, 0.12, 0.05);
  const std::vector<double> frictions{0.55, 0.35, 0.75}, densities{110, 80, 140};
  std::vector<std::unique_ptr<InternalModel>> owned;
  std::vector<const InternalModel*> members;
  for (std::size_t i = 0; i < frictions.size(); ++i) {
    NominalPhysics p;
    p.friction = frictions[i];
    p.density = densities[i];
    owned.push_back(std::make_unique<InternalModel>(f.statics, f.hand, size, p));
    members.push_back(owned.back().get());
  }
  const ObjectView box = box_at_the_wall(size);
  PushAction tilt;
  tilt.contact = Eigen::Vector3d(0.5, 0.26 - size.y(), 0.02);
  tilt.normal = -Eigen::Vector3d::UnitY();
  tilt.motion = Eigen::Vector3d(0, std::cos(65 * M_PI / 180), std::sin(65 * M_PI / 180)) * 0.08;
  PushAction along;  // then a slide along the wall from wherever the tilt left it
  along.contact = Eigen::Vector3d(0.5 - size.x() / 2, 0.26 - size.y() + 0.02, 0.035);
  along.normal = -Eigen::Vector3d::UnitX();
  along.motion = Eigen::Vector3d(0.06, 0, 0);

  // The first seeds whose friction is high and low.
  auto seed_where = [](auto pred) {
    for (uint64_t seed = 0;; ++seed)
      if (const sim::EpisodeSpec e = sim::sample_episode(seed); pred(e.friction)) return e;
  };
  for (const sim::EpisodeSpec& e : {seed_where([](double mu) { return mu > 0.72; }),
                                    seed_where([](double mu) { return mu < 0.38; })}) {
    NominalPhysics truth;
    truth.friction = e.friction;
    truth.density = e.density;
    const InternalModel world(f.statics, f.hand, size, truth);
    InternalModel::Data w(world);
    PhysicsBelief belief(members.size(), 0.01);
    const double before = std::abs(belief.mean(frictions) - e.friction);
    ObjectView seen = box;
    w.start(box.pose, 0.2);
    for (const PushAction& push : {tilt, along}) {
      PushOutcome o{seen, push};
      w.push(push, {});
      o.after = w.box_pose();
      o.after_size = size;
      const std::vector<double> errors = replay_errors(members, o, {});
      belief.update(errors);
      std::printf("seed %llu (friction %.2f, density %.0f): replay errors %.3f %.3f %.3f m, belief %.2f %.2f %.2f\n",
                  static_cast<unsigned long long>(e.seed), e.friction, e.density, errors[0], errors[1], errors[2],
                  belief.weights()[0], belief.weights()[1], belief.weights()[2]);
      // The next push starts where the world left the box (the surface moves with it).
      const Eigen::Isometry3d moved = o.after * seen.pose.inverse();
      for (std::size_t i = 0; i + 2 < seen.surface.size(); i += 3) {
        const Eigen::Vector3d p = moved * Eigen::Vector3d(seen.surface[i], seen.surface[i + 1], seen.surface[i + 2]);
        const Eigen::Vector3d n = moved.linear() * Eigen::Vector3d(seen.surface_normals[i], seen.surface_normals[i + 1],
                                                                   seen.surface_normals[i + 2]);
        for (int k = 0; k < 3; ++k) {
          seen.surface[i + k] = static_cast<float>(p[k]);
          seen.surface_normals[i + k] = static_cast<float>(n[k]);
        }
      }
      seen.pose = o.after;
    }
    const double after = std::abs(belief.mean(frictions) - e.friction);
    EXPECT_LT(after, before - 0.05) << "seed " << e.seed << ": the belief's friction moves towards the sim's";
    const std::size_t nearest = e.friction > 0.55 ? 2 : 1;
    EXPECT_EQ(belief.plausible(0.0).front(), nearest) << "seed " << e.seed;
  }
}

// The check that makes a graspable end worth more than goal flow alone: a thin box
// lying flat has no grasp, stood up in the open it has, and stood up pressed against
// a wall across its thin side it has none again (no finger fits between).
TEST(Mpc, GraspCheckTellsAStandingBoxFromOnePressedAgainstAWall) {
  auto& f = fixture();
  planners::CollisionWorld world(kScene);
  const Eigen::Vector3d size(0.16, 0.12, 0.035);
  const GraspCheck graspable = grasp_check(f.models.hand, world, size);
  Eigen::Isometry3d flat = Eigen::Isometry3d::Identity();
  flat.translation() = Eigen::Vector3d(0.5, 0.0, 0.01 + size.z() / 2);
  EXPECT_FALSE(graspable(flat));
  Eigen::Isometry3d standing(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()));  // the thin side along y
  standing.translation() = Eigen::Vector3d(0.5, 0.0, 0.01 + size.y() / 2);
  EXPECT_TRUE(graspable(standing));
  Eigen::Isometry3d at_wall = standing;
  at_wall.translation().y() = 0.26 - size.z() / 2;  // the +y wall's inner face
  EXPECT_FALSE(graspable(at_wall));
}

TEST(Mpc, TheChosenActionLowersGoalFlowInTheModel) {
  auto& f = fixture();
  const Seen s = observe(3);
  InternalModel model(f.statics, f.hand, s.view.size, {});
  MpcParams p;  // its 96 rollouts, not the clock, bound the search: the same decision however slow the build
  const Decision d = decide(model, s.view, s.goal, nullptr, p);
  std::printf("goal flow %.3f -> %.3f m predicted, %d rollouts in %d iterations, %.2f s\n", d.goal_flow_now,
              d.predicted_goal_flow, d.rollouts, d.iterations, d.seconds);
  ASSERT_TRUE(d.found) << d.why_not;
  EXPECT_LT(d.predicted_goal_flow, d.goal_flow_now - 0.005);
  // Replaying the action in a fresh model predicts the same.
  InternalModel::Data replay(model);
  replay.start(s.view.pose, 0.2);
  replay.push(d.action, p.rollout);
  // The goal's resting pose where the box ends up, as the decision scores it (goal_anywhere).
  const Eigen::Isometry3d goal_there = reposing::goal_at(s.goal, replay.box_pose());
  EXPECT_NEAR(reposing::goal_flow(reposing::object_points(s.view.surface, s.view.pose), replay.box_pose(), goal_there),
              d.predicted_goal_flow, 0.01);
}

// decide_from() starts the search at the pushes it is given: with rollouts for those
// alone it decides among them as decide_among() does; with more, the search goes on
// from them and never ends worse (one model, no reach check), in exactly the rollouts asked.
TEST(Mpc, ASearchFromGivenPushesStartsAtTheirBestAndOnlyImprovesOnIt) {
  auto& f = fixture();
  const Seen s = observe(3);
  InternalModel model(f.statics, f.hand, s.view.size, {});
  MpcParams p;
  p.max_rollouts = 24;
  p.seed = 7;
  const Decision searched = decide(model, s.view, s.goal, nullptr, p);
  ASSERT_TRUE(searched.found) << searched.why_not;
  // A deliberately poor set: pushes straight down on the box's top, and one fair push.
  std::vector<PushAction> given;
  for (int i = 0; i < 5; ++i) {
    const Eigen::Vector3d top = s.view.pose * Eigen::Vector3d(0.01 * i, 0, s.view.size.z() / 2);
    given.push_back({top, Eigen::Vector3d::UnitZ(), Eigen::Vector3d(0, 0, -0.03)});
  }
  given.push_back(searched.action);
  p.max_rollouts = static_cast<int>(given.size());
  const Decision among = decide_among({&model}, s.view, s.goal, given, nullptr, p);
  const Decision from_given = decide_from({&model}, s.view, s.goal, given, nullptr, p);
  ASSERT_TRUE(among.found && from_given.found);
  EXPECT_EQ(from_given.rollouts, static_cast<int>(given.size()));
  EXPECT_EQ(from_given.action.contact, among.action.contact);
  EXPECT_EQ(from_given.action.motion, among.action.motion);
  p.max_rollouts = static_cast<int>(given.size()) + p.samples;
  const Decision further = decide_from({&model}, s.view, s.goal, given, nullptr, p);
  ASSERT_TRUE(further.found) << further.why_not;
  EXPECT_EQ(further.rollouts, p.max_rollouts);
  EXPECT_EQ(further.iterations, 2) << "the given pushes, then one batch of the search";
  EXPECT_LE(further.predicted_cost, among.predicted_cost);
}

// Bounded by rollouts (the default), a decision is a function of its inputs and seed:
// the same on one thread or two, with exactly the rollouts asked for.
TEST(Mpc, ADecisionByRolloutsIsTheSameOnAnyNumberOfThreads) {
  auto& f = fixture();
  const Seen s = observe(5);
  InternalModel model(f.statics, f.hand, s.view.size, {});
  planners::CollisionWorld world(kScene);
  world.set_object({s.view.pose, s.view.size});
  std::vector<Decision> d;
  for (int threads : {1, 2, 1}) {
    MpcParams p;
    p.max_rollouts = 70;  // two whole batches of 32 and a cut one of 6
    p.threads = threads;
    p.seed = 42;
    d.push_back(decide(model, s.view, s.goal, push_plan_check(f.models.robot, world, planners::RobotModel::kHome, {}),
                       p, hand_clear_check(f.models.hand, world, 0.05)));
  }
  for (const Decision& x : d) {
    ASSERT_TRUE(x.found) << x.why_not;
    EXPECT_EQ(x.rollouts, 70);
    EXPECT_EQ(x.iterations, 3);
    EXPECT_EQ(x.action.contact, d[0].action.contact);
    EXPECT_EQ(x.action.motion, d[0].action.motion);
    EXPECT_EQ(x.predicted_goal_flow, d[0].predicted_goal_flow);
  }
}

// The ensemble re-scores a candidate only once it could come next (with the worst case,
// a robust cost is at least the nominal one), and decides as re-scoring them all does
// (a quantile under 1 that still takes the largest of three costs re-scores them all):
// the same push, its cost and the same reach checks, also when the first few the arm
// is asked about are out of its reach and the order must go deeper.
TEST(Mpc, TheEnsembleReScoresOnlyWhatCouldComeFirstAndDecidesAsReScoringThemAll) {
  auto& f = fixture();
  const Seen s = observe(5);
  NominalPhysics slippery, grippy;
  slippery.friction = 0.35;
  slippery.density = 80;
  grippy.friction = 0.75;
  grippy.density = 140;
  const InternalModel nominal(f.statics, f.hand, s.view.size, {}), low(f.statics, f.hand, s.view.size, slippery),
      high(f.statics, f.hand, s.view.size, grippy);
  for (int out_of_reach : {0, 3}) {
    std::vector<Decision> d;
    std::vector<std::vector<PushAction>> asked(2);
    for (double quantile : {1.0, 0.99}) {
      MpcParams p;
      p.max_rollouts = 40;
      p.robust_candidates = 12;
      p.robust_quantile = quantile;
      p.seed = 9;
      p.threads = 2;
      auto& log = asked[d.size()];
      const ReachCheck reach = [&log, out_of_reach](const PushAction& a) {
        log.push_back(a);
        return static_cast<int>(log.size()) <= out_of_reach ? std::string("out of reach") : std::string();
      };
      d.push_back(decide({&nominal, &low, &high}, s.view, s.goal, reach, p));
      ASSERT_TRUE(d.back().found) << d.back().why_not;
    }
    std::printf("%d out of reach: %d re-scoring rollouts against %d\n", out_of_reach, d[0].robust_rollouts,
                d[1].robust_rollouts);
    EXPECT_EQ(d[1].robust_rollouts, 2 * 12);
    EXPECT_LT(d[0].robust_rollouts, d[1].robust_rollouts);
    EXPECT_EQ(d[0].rollouts - d[0].robust_rollouts, 40);
    EXPECT_EQ(d[0].action.contact, d[1].action.contact);
    EXPECT_EQ(d[0].action.motion, d[1].action.motion);
    EXPECT_EQ(d[0].predicted_cost, d[1].predicted_cost);
    EXPECT_EQ(d[0].nominal_cost, d[1].nominal_cost);
    EXPECT_EQ(d[0].predicted_blocked, d[1].predicted_blocked);
    EXPECT_EQ(d[0].predicted_graspable, d[1].predicted_graspable);
    EXPECT_EQ(d[0].reach_rejected, out_of_reach);
    ASSERT_EQ(asked[0].size(), asked[1].size());
    for (std::size_t i = 0; i < asked[0].size(); ++i) {
      EXPECT_EQ(asked[0][i].contact, asked[1][i].contact) << i;
      EXPECT_EQ(asked[0][i].motion, asked[1][i].motion) << i;
    }
  }
}

// A clocked decision starts no work past its deadlines: no search iteration after the
// search's share of the budget, no reach check after the whole budget (what is under
// way then finishes). The test watches when decide() calls the clear and reach checks,
// and so asserts what the decision does with its clock, not how long a loaded machine
// takes to do it.
TEST(Mpc, KeepsToItsTimeBudget) {
  using Clock = std::chrono::steady_clock;
  // Between decide() looking at its clock and making the call the test times, a loaded
  // machine's scheduler may hold the thread back this long.
  constexpr double kJitter = 0.05;
  auto& f = fixture();
  const Seen s = observe(5);
  InternalModel model(f.statics, f.hand, s.view.size, {});
  for (double budget : {0.3, 1.0}) {
    MpcParams p;
    p.time_budget_s = budget;
    p.max_rollouts = 0;  // the budget alone
    p.samples = 8;       // iterations short against the budget, so that several start
    p.reach_share = 0.5;
    p.max_reach_checks = 1000;
    const double search_s = budget * (1 - p.reach_share);
    std::vector<Clock::time_point> clear_calls, reach_calls;
    // Every candidate is clear to start, so each iteration draws its `samples` first
    // pushes with as many calls.
    const ClearCheck clear = [&](const PushAction&) {
      clear_calls.push_back(Clock::now());
      return true;
    };
    // A planner that takes 40 ms a push and finds every one out of reach: without the
    // deadline the checks would go on through every candidate, well past the budget.
    const ReachCheck unreachable = [&](const PushAction&) {
      reach_calls.push_back(Clock::now());
      std::this_thread::sleep_for(std::chrono::milliseconds(40));
      return std::string("out of reach for this test");
    };
    const Decision d = decide(model, s.view, s.goal, unreachable, p, clear);
    // decide()'s own start, or a moment after it: a call it made before a deadline is
    // before the same deadline counted from here.
    const auto t0 = Clock::now() - std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(d.seconds));
    auto since_t0 = [&](Clock::time_point t) { return std::chrono::duration<double>(t - t0).count(); };
    const auto samples = static_cast<std::size_t>(p.samples);
    std::printf("budget %.1f s: %.2f s, %d rollouts in %d iterations, the last begun at %.3f s; %zu reach checks, the "
                "last at %.3f s\n",
                budget, d.seconds, d.rollouts, d.iterations,
                clear_calls.empty() ? 0.0 : since_t0(clear_calls[(clear_calls.size() - 1) / samples * samples]),
                reach_calls.size(), reach_calls.empty() ? 0.0 : since_t0(reach_calls.back()));
    EXPECT_GT(d.rollouts, 0);
    EXPECT_FALSE(d.found);
    // The first iteration starts whatever the clock says; every later one within the
    // search's share.
    ASSERT_EQ(clear_calls.size(), samples * static_cast<std::size_t>(d.iterations));
    for (std::size_t i = samples; i < clear_calls.size(); i += samples)
      EXPECT_LT(since_t0(clear_calls[i]), search_s + kJitter) << "iteration " << i / samples;
    // The first reach check is made whatever the clock says; every later one within the
    // budget.
    ASSERT_GE(reach_calls.size(), 1u);
    for (std::size_t i = 1; i < reach_calls.size(); ++i)
      EXPECT_LT(since_t0(reach_calls[i]), budget + kJitter) << "reach check " << i;
  }
}

// The whole loop against the simulator: observe, decide, plan the push, run it on the
// arm, go home, observe again. A box lying flat against a wall ends up tilted.
TEST(Mpc, ChosenPushesTiltABoxAgainstAWallInTheSim) {
  auto& f = fixture();
  const uint64_t kSeed = 0;  // a flat box against the +y wall
  const auto spec = sim::sample_episode(kSeed);
  ASSERT_NE(spec.placement, "open");  // a flat box against a wall
  sim::World world(kScene);
  sim::DepthCameras cams(world.model(), 640, 480);
  world.reset(spec);
  auto observe = [&] { return perception::estimate_object(sim::fuse_cloud(cams.render(world.data()), {}).xyz); };
  auto obj = observe();
  const auto goal = pose_reasoner::reason_goal(obj.box_pose, obj.box_size, f.models.robot, f.models.world, f.models.hand);
  ASSERT_TRUE(goal.found);
  const Eigen::Vector3d first_size = obj.box_size;
  double tilt_deg = 0;
  for (int step = 0; step < 6 && tilt_deg < 45; ++step) {
    InternalModel model(f.statics, f.hand, obj.box_size, {});
    MpcParams p;
    p.time_budget_s = 60;  // a fixed number of rollouts on one thread: the same decisions every run
    p.max_rollouts = 100;
    p.threads = 1;
    p.seed = 1 + step;
    p.rollout.speed_mps = 0.08;
    f.models.world.set_object({obj.box_pose, obj.box_size});
    const planners::Joints start = testing::arm_joints(world);
    ReachOptions reach;
    reach.speed_mps = p.rollout.speed_mps;
    const ObjectView view{obj.box_pose, obj.box_size, obj.completed, obj.completed_normals, obj.floor_z};
    const Decision d = decide(model, view, goal.goal.pose, push_plan_check(f.models.robot, f.models.world, start, reach),
                              p, hand_clear_check(f.models.hand, f.models.world, reach.standoff_m));
    if (!d.found) {
      std::printf("step %d: no action: %s\n", step, d.why_not.c_str());
      continue;
    }
    planners::PushRequest r;
    r.contact = d.action.contact;
    r.normal = d.action.normal;
    r.motion = d.action.motion;
    r.speed_mps = p.rollout.speed_mps;
    const auto plan = planners::plan_push(f.models.robot, f.models.world, start, r, {});
    ASSERT_TRUE(plan.ok()) << plan.message;  // the reachability check made this very plan
    const std::string stopped = testing::run_segments(world, plan.segments);  // may stop early against the wall
    std::printf("  contact %.3f %.3f %.3f motion %.3f %.3f %.3f %s\n", r.contact.x(), r.contact.y(), r.contact.z(), r.motion.x(), r.motion.y(), r.motion.z(), stopped.c_str());
    ASSERT_EQ(testing::return_home(world, f.models.robot, f.models.world), "");
    // Ground truth only to judge the outcome: the box's thin (z) axis against the vertical.
    const auto b = world.box_truth();
    const Eigen::Quaterniond q(b.quaternion[0], b.quaternion[1], b.quaternion[2], b.quaternion[3]);
    tilt_deg = std::acos(std::min(1.0, std::abs((q * Eigen::Vector3d::UnitZ()).z()))) * 180 / M_PI;
    std::printf("step %d: predicted goal flow %.3f, box tilted %.0f deg at rest\n", step, d.predicted_goal_flow, tilt_deg);
    obj = observe();
    Eigen::Vector3d size;
    obj.box_pose = reposing::align_axes(obj.box_pose, obj.box_size, first_size, &size);
    obj.box_size = size;
  }
  EXPECT_GT(tilt_deg, 45);
}

}  // namespace
}  // namespace exg::reposer_mpc

