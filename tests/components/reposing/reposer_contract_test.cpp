// Every reposer held to one contract (the OMPL habit: one interface, one test suite,
// many planners). On a real render of a sampled episode, seen through perception and
// given the pose reasoner's goal, a reposer proposes a push on the box that the hand
// can start; the same problem gives the same proposal; a box beyond the arm's reach
// gets no push and a reason; a malformed problem is refused. A new reposer joins by
// adding a line to kReposers.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>

#include "components/reposer_guided/guided_reposer.hpp"
#include "components/reposer_learned/learned_reposer.hpp"
#include "components/reposer_mpc/mpc_reposer.hpp"
#include "components/reposer_mpc/reachability.hpp"
#include "tests/support/observe.hpp"

namespace exg::reposing {
namespace {

const std::string kScene = EXG_SOURCE_DIR "/models/scene.xml";

// reposer_guided with the committed policy over a model at `physics` and an ensemble of `others`.
std::unique_ptr<reposer_guided::GuidedReposer> guided(const reposer_mpc::NominalPhysics& physics,
                                                      const std::vector<reposer_mpc::NominalPhysics>& others) {
  auto model = std::make_unique<reposer_mpc::MpcReposer>(kScene, physics);
  model->variants = others;
  return std::make_unique<reposer_guided::GuidedReposer>(std::move(model), EXG_SOURCE_DIR "/models/policies/learned.pt",
                                                         kScene, planners::default_gripper());
}

struct NamedReposer {
  std::string name;
  std::function<std::unique_ptr<Reposer>()> make;
};

const NamedReposer kReposers[] = {
    {"mpc",
     [] {
       auto r = std::make_unique<reposer_mpc::MpcReposer>(kScene, reposer_mpc::NominalPhysics{});
       r->params.max_rollouts = 48;  // a quick decision; the contract does not depend on the budget
       return std::unique_ptr<Reposer>(std::move(r));
     }},
    {"learned",
     [] {
       return std::unique_ptr<Reposer>(
           std::make_unique<reposer_learned::LearnedReposer>(EXG_SOURCE_DIR "/models/policies/learned.pt", kScene));
     }},
    {"guided",
     [] { return std::unique_ptr<Reposer>(guided(reposer_mpc::NominalPhysics{}, {})); }},
};

// Episode `seed` as the executive would ask about it: perception's box and surface
// from the three cameras, the pose reasoner's goal, the arm at home.
ReposeProblem observe(uint64_t seed) {
  grasping::GraspModels models;
  const testing::Observed o = testing::observe_episode(seed, models);
  EXPECT_TRUE(o.goal.found);
  return testing::repose_problem(o, seed);
}

const ReposeProblem& problem() {
  static const ReposeProblem p = observe(3);
  return p;
}

class Contract : public ::testing::TestWithParam<NamedReposer> {
 protected:
  static std::unique_ptr<Reposer>& reposer_of(const std::string& name) {
    static std::map<std::string, std::unique_ptr<Reposer>> made;
    return made[name];
  }
  Reposer& reposer() {
    auto& r = reposer_of(GetParam().name);
    if (!r) r = GetParam().make();
    return *r;
  }
};

TEST_P(Contract, ProposesAPushOnTheBoxThatTheHandCanStart) {
  const ReposeProposal p = reposer().propose(problem());
  ASSERT_TRUE(p.found) << p.why_not;
  EXPECT_NEAR(perception::box_surface_distance(problem().X_WB, problem().box_size, p.push.contact), 0.0, 0.015)
      << "on the fitted box's surface";
  EXPECT_NEAR(p.push.normal.norm(), 1.0, 1e-6);
  EXPECT_GT(p.push.motion.norm(), 0.0);
  EXPECT_LE(p.push.motion.norm(), 0.3);
  EXPECT_TRUE(std::isfinite(p.goal_flow_now) && p.goal_flow_now > 0) << p.goal_flow_now;
  EXPECT_GT(p.candidates, 0);
  EXPECT_FALSE(p.summary.empty());
  // The hand alone is clear of the scene before, at and after the push.
  grasping::GraspModels models;
  EXPECT_TRUE(reposer_mpc::push_checks(models, problem()).clear(p.push));
}

TEST_P(Contract, TheSameProblemGivesTheSameProposal) {
  const ReposeProposal a = reposer().propose(problem()), b = reposer().propose(problem());
  EXPECT_EQ(a.found, b.found);
  EXPECT_EQ(a.push.contact, b.push.contact);
  EXPECT_EQ(a.push.normal, b.push.normal);
  EXPECT_EQ(a.push.motion, b.push.motion);
  EXPECT_EQ(a.why_not, b.why_not);
  EXPECT_EQ(a.candidates, b.candidates);
}

TEST_P(Contract, ABoxBeyondTheArmsReachGetsNoPushAndAReason) {
  ReposeProblem far = problem();
  const Eigen::Vector3d away(1.5, 0, 0);  // past the table's end, beyond the arm's 0.85 m
  far.X_WB.pretranslate(away);
  far.X_WG.pretranslate(away);
  for (std::size_t i = 0; i < far.surface.size(); i += 3) far.surface[i] += static_cast<float>(away.x());
  const ReposeProposal p = reposer().propose(far);
  std::printf("%s, 1.5 m away: %s\n", GetParam().name.c_str(), p.why_not.c_str());
  EXPECT_FALSE(p.found);
  EXPECT_FALSE(p.why_not.empty());
}

TEST_P(Contract, AMalformedProblemIsRefused) {
  const std::vector<std::pair<std::string, std::function<void(ReposeProblem&)>>> wrongs{
      {"no normals", [](ReposeProblem& p) { p.surface_normals.clear(); }},
      {"no surface", [](ReposeProblem& p) { p.surface.clear(), p.surface_normals.clear(); }},
      {"a flat box", [](ReposeProblem& p) { p.box_size.z() = 0; }},
      {"a pose not finite", [](ReposeProblem& p) { p.X_WB.translation().x() = NAN; }},
      {"a goal not finite", [](ReposeProblem& p) { p.X_WG.translation().y() = INFINITY; }},
      {"joints not finite", [](ReposeProblem& p) { p.joints[2] = NAN; }},
      {"no push speed", [](ReposeProblem& p) { p.push_speed_mps = 0; }},
  };
  for (const auto& [what, wrong] : wrongs) {
    ReposeProblem p = problem();
    wrong(p);
    EXPECT_THROW(reposer().propose(p), std::invalid_argument) << what;
  }
}

// The test: reposer_guided rolls out as many pushes as its `candidates` says,
// and re-scores as many of them as `robust_candidates` says in each other model: all of
// them with a quantile under 1, and with the worst case (the default) only those that
// could come first, deciding the same.
TEST(Guided, ADecisionsRolloutsAreWhatItsParametersSay) {
  reposer_mpc::NominalPhysics slippery, grippy;
  slippery.friction = 0.35;
  grippy.friction = 0.75;
  auto r = guided(reposer_mpc::NominalPhysics{}, {slippery, grippy});
  r->tip_angles_deg.clear();  // the actor's push alone at each point
  for (const auto& [candidates, robust] : {std::pair{6, 0}, std::pair{6, 3}, std::pair{3, 12}}) {
    r->candidates = candidates;
    r->model().params.robust_candidates = robust;
    r->model().params.robust_quantile = 0.99;  // of three costs, the largest as well
    const ReposeProposal all = r->propose(problem());
    r->model().params.robust_quantile = 1.0;
    const ReposeProposal p = r->propose(problem());
    std::printf("candidates %d, robust %d: %d rollouts (%d re-scoring them all), %s\n", candidates, robust,
                p.candidates, all.candidates, p.summary.c_str());
    const int rescoring = 2 * std::min(candidates, robust);
    EXPECT_EQ(all.candidates, candidates + rescoring) << all.why_not;
    EXPECT_LE(p.candidates, candidates + rescoring);
    EXPECT_GE(p.candidates, candidates + std::min(rescoring, 2)) << "the first at least";
    EXPECT_EQ(p.push.contact, all.push.contact);
    EXPECT_EQ(p.push.motion, all.push.motion);
  }
  // With two tips at each point besides: at most three pushes a point (tips only from
  // side faces, and only where the hand can start them).
  r->tip_angles_deg = {30, 60};
  r->candidates = 6;
  r->model().params.robust_candidates = 0;
  const ReposeProposal tipped = r->propose(problem());
  std::printf("6 points with tips: %d rollouts\n", tipped.candidates);
  EXPECT_GE(tipped.candidates, 6);
  EXPECT_LE(tipped.candidates, 18);
  // A search that goes on from those pushes: its rollouts in all, and the re-scoring.
  r->model().guide_starts_search = true;
  r->model().params.max_rollouts = 30;
  r->model().params.robust_candidates = 3;
  r->model().params.robust_quantile = 0.99;  // re-scoring every one of the 3
  const ReposeProposal searched = r->propose(problem());
  std::printf("a search of 30 from them: %d rollouts, %s\n", searched.candidates, searched.summary.c_str());
  EXPECT_EQ(searched.candidates, 30 + 2 * 3) << searched.why_not;
}

// A guide with nothing the arm can carry out would give the same nothing at the next
// step (it sees the same box): reposer_mpc's search decides instead, in the rollouts
// `fallback_rollouts` says.
TEST(Guided, WhenNoneOfTheCriticsPushesCanBeCarriedOutASearchDecides) {
  auto r = guided(reposer_mpc::NominalPhysics{}, {});
  r->model().guide = [](const ReposeProblem&, const reposer_mpc::ClearCheck&) { return std::vector<Push>{}; };
  r->model().fallback_rollouts = 0;
  const ReposeProposal none = r->propose(problem());
  EXPECT_FALSE(none.found);
  EXPECT_EQ(none.why_not, "no pushes given");
  r->model().fallback_rollouts = 24;
  const ReposeProposal searched = r->propose(problem());
  ASSERT_TRUE(searched.found) << searched.why_not;
  EXPECT_EQ(searched.candidates, 24);
  EXPECT_NE(searched.summary.find("searched"), std::string::npos) << searched.summary;
}

// A large box lying in the open has no one push that stands it up: the critic's best
// only slide it about. Once a step has got the box no nearer the goal, a search of
// two-push sequences (to a wall, then a tip against it) finds a way nearer, in the
// rollouts `two_push_rollouts` says, and its first push is the proposal. Not at the
// first step, nor where one push gets nearer.
TEST(Guided, WhenOnePushAtATimeGetsNowhereATwoPushPlanDecides) {
  ReposeProblem large = observe(86);  // 0.24 x 0.14 x 0.03 m, flat, in the open
  auto r = guided(reposer_mpc::NominalPhysics{}, {});
  r->model().two_push_rollouts = 32;
  const ReposeProposal first = r->propose(large);
  ASSERT_TRUE(first.found) << first.why_not;
  std::printf("step 0: %s\n", first.summary.c_str());
  EXPECT_GT(first.predicted_goal_flow, first.goal_flow_now - 0.005) << "the critic's best gets no nearer";
  EXPECT_EQ(first.summary.find("two-push"), std::string::npos) << "no step has got nowhere yet";
  large.step = 2;  // a step missed: nothing is known of the one before
  EXPECT_EQ(r->propose(large).summary.find("two-push"), std::string::npos);
  large.step = 3;  // the box where it was: the push got nowhere
  const ReposeProposal two = r->propose(large);
  std::printf("step 3: %s\n", two.summary.c_str());
  ASSERT_TRUE(two.found) << two.why_not;
  EXPECT_NE(two.summary.find("two-push plans chosen"), std::string::npos) << two.summary;
  EXPECT_EQ(two.candidates, first.candidates + 32);
  EXPECT_FALSE(reposer_mpc::alike(two.push, first.push)) << "the plan's first push, not the critic's";
  EXPECT_TRUE(std::isfinite(two.predicted_goal_flow)) << "after the push proposed";
  // The plan's first push got nowhere either: its second, moved with the box, is one
  // more candidate besides the critic's (and a search follows where it gets nowhere).
  large.step = 4;
  const ReposeProposal then = r->propose(large);
  std::printf("step 4: %s\n", then.summary.c_str());
  ASSERT_TRUE(then.found) << then.why_not;
  EXPECT_EQ((then.candidates - first.candidates) % 32, 1) << then.summary;
  large.step = 6;  // a step missed: no plan goes on, and none is searched
  EXPECT_EQ(r->propose(large).candidates, first.candidates);
  // Seed 3's box lies against a wall, where the critic's tips get it nearer.
  ReposeProblem near_wall = problem();
  ASSERT_TRUE(r->propose(near_wall).found);
  near_wall.step = 1;
  const ReposeProposal tip = r->propose(near_wall);
  ASSERT_TRUE(tip.found) << tip.why_not;
  EXPECT_TRUE(tip.predicted_goal_flow < tip.goal_flow_now - 0.005 || tip.summary.find(", graspable") != std::string::npos)
      << "one push gets it nearer, or where a grasp fits: " << tip.summary;
  EXPECT_EQ(tip.summary.find("two-push"), std::string::npos) << tip.summary;
}

// The critic ranks the same push first for the same box: after pushes that left the box
// where it was (the arm gave up on them), the next step proposes none of them again.
TEST(Guided, DoesNotProposeAgainPushesThatLeftTheBoxWhereItWas) {
  auto r = guided(reposer_mpc::NominalPhysics{}, {});
  const auto like = reposer_mpc::alike;
  // The box where it was at every step, as perception sees it after pushes that did nothing.
  std::vector<ReposeProblem> steps(3, problem());
  for (int i = 0; i < 3; ++i) steps[static_cast<std::size_t>(i)].step = i;
  for (const bool skip : {false, true}) {
    r->model().skip_unmoved_repeat = skip;
    std::vector<Push> made;
    for (const ReposeProblem& s : steps) {
      const ReposeProposal p = r->propose(s);
      ASSERT_TRUE(p.found) << p.why_not;
      made.push_back(p.push);
    }
    if (!skip) {
      EXPECT_TRUE(like(made[0], made[1]) && like(made[0], made[2])) << "the same box, the same push";
    } else {
      EXPECT_FALSE(like(made[1], made[0]));
      EXPECT_FALSE(like(made[2], made[0]) || like(made[2], made[1])) << "neither of the two before";
    }
  }
}

INSTANTIATE_TEST_SUITE_P(EveryReposer, Contract, ::testing::ValuesIn(kReposers),
                         [](const ::testing::TestParamInfo<NamedReposer>& i) { return i.param.name; });

}  // namespace
}  // namespace exg::reposing
