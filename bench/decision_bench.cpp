// What one re-posing decision costs, each reposer on the same problems: the sim's
// episodes observed as the system observes them (render, perception, the pose
// reasoner's goal), then reposer_mpc, reposer_guided (as its component makes it, and
// with the model's hand at the executive's speed, and searching on as it once did) and
// reposer_learned each propose the first push, one after another on each seed, so the
// machine's load falls on them alike. Medians, and ratios against reposer_mpc's
// decisions in the same command. The reposers are built with their components' defaults.
//   exg_bench_decision [--seeds N] [--seed S] [--only NAME] [--json PATH]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <malloc.h>

#include <CLI/CLI.hpp>

#include "bench/rows.hpp"
#include "components/reposer_guided/guided_reposer.hpp"
#include "components/reposer_guided/model_defaults.hpp"
#include "components/reposer_learned/learned_reposer.hpp"
#include "components/reposer_mpc/model_parameters.hpp"
#include "components/reposing/seeds.hpp"
#include "tests/support/observe.hpp"

using namespace exg;

namespace {

const std::string kScene = EXG_SOURCE_DIR "/models/scene.xml";
const std::string kPolicy = EXG_SOURCE_DIR "/models/policies/learned.pt";

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

std::unique_ptr<reposer_mpc::MpcReposer> mpc_as_component(const reposer_mpc::ModelDefaults& defaults = {}) {
  component::Parameters p;
  reposer_mpc::declare_model_parameters(p, defaults);
  auto r = reposer_mpc::make_mpc_reposer(p);
  reposer_mpc::apply_model_parameters(p, *r);
  return r;
}

struct Contender {
  std::string name;
  std::unique_ptr<reposing::Reposer> reposer;
  std::vector<double> seconds;
  int found = 0;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"What one re-posing decision of each reposer costs, on the sim's own first observations"};
  int seeds = 10;
  uint64_t first_seed = 0;
  std::string json;
  app.add_option("--seeds", seeds, "episodes whose first decision is timed")->check(CLI::Range(1, 1000));
  app.add_option("--seed", first_seed, "the first episode's seed");
  std::string only;
  app.add_option("--json", json, "append the figures to this file (bench/rows.hpp)");
  app.add_option("--only", only, "time only the reposers whose name holds this (e.g. \"alone\", to profile one)");
  bool actions = false;
  app.add_flag("--actions", actions,
               "print each push decided (contact and motion, nine decimals): a change that should only make decisions "
               "faster must print the same");
  CLI11_PARSE(app, argc, argv);
  // As exg_container runs the reposers (runtime/container/main.cpp): blocks over 128 KiB
  // mapped and unmapped with each allocation, so a decision pays for its fresh pages.
  mallopt(M_MMAP_THRESHOLD, 128 * 1024);

  grasping::GraspModels models;
  const planners::GripperFacts gripper = planners::default_gripper();
  std::vector<Contender> contenders;
  contenders.push_back({"reposer_mpc", mpc_as_component(), {}, 0});
  // reposer_guided as its component makes it (its model's defaults: model_defaults.hpp),
  // and as it was.
  auto guided = [&](const reposer_mpc::ModelDefaults& defaults, int search_rollouts) {
    auto r = std::make_unique<reposer_guided::GuidedReposer>(mpc_as_component(defaults), kPolicy, kScene, gripper);
    r->model().fallback_rollouts = reposer_guided::kFallbackRollouts;
    r->model().guide_starts_search = search_rollouts > 0;
    if (search_rollouts > 0) r->model().params.max_rollouts = search_rollouts;
    return r;
  };
  reposer_mpc::ModelDefaults at_executive_speed = reposer_guided::kModelDefaults;
  at_executive_speed.rollout_speedup = 1;
  reposer_mpc::ModelDefaults elliptic = reposer_guided::kModelDefaults;
  elliptic.friction_cone = "elliptic";
  contenders.push_back({"reposer_guided (the critic's pushes alone, the model's hand twice as fast)",
                        guided(reposer_guided::kModelDefaults, 0), {}, 0});
  contenders.push_back({"reposer_guided, the model's hand twice as fast and its friction cone the sim's elliptic one",
                        guided(elliptic, 0), {}, 0});
  contenders.push_back({"reposer_guided, the model's hand as fast as the executive's", guided(at_executive_speed, 0), {}, 0});
  contenders.push_back({"reposer_guided, searching on from the critic's pushes (40 rollouts, hand as fast)",
                        guided(at_executive_speed, 40), {}, 0});
  contenders.push_back(
      {"reposer_learned", std::make_unique<reposer_learned::LearnedReposer>(kPolicy, kScene, gripper), {}, 0});

  if (!only.empty())
    std::erase_if(contenders, [&](const Contender& c) { return c.name.find(only) == std::string::npos; });
  if (contenders.empty()) {
    std::fprintf(stderr, "no reposer's name holds \"%s\"\n", only.c_str());
    return 2;
  }
  int problems = 0;
  for (int e = 0; e < seeds; ++e) {
    const uint64_t seed = first_seed + static_cast<uint64_t>(e);
    testing::Observed seen;
    try {
      seen = testing::observe_episode(seed, models);
    } catch (const perception::PerceptionError& err) {
      std::printf("seed %llu: not seen (%s)\n", static_cast<unsigned long long>(seed), err.what());
      continue;
    }
    if (!seen.goal.found) continue;
    const reposing::ReposeProblem problem = testing::repose_problem(seen, reposing::mix_seed(seed, 0));
    ++problems;
    std::printf("seed %llu:", static_cast<unsigned long long>(seed));
    for (Contender& c : contenders) {
      const auto t0 = std::chrono::steady_clock::now();
      const reposing::ReposeProposal p = c.reposer->propose(problem);
      c.seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      c.found += p.found;
      std::printf("  %.3f s%s", c.seconds.back(), p.found ? "" : " (none)");
      if (actions && p.found)
        std::printf(" [%.9f %.9f %.9f | %.9f %.9f %.9f]", p.push.contact.x(), p.push.contact.y(), p.push.contact.z(),
                    p.push.motion.x(), p.push.motion.y(), p.push.motion.z());
    }
    std::printf("\n");
  }
  std::vector<bench::Row> rows;
  const double mpc = median(contenders.front().seconds);
  for (const Contender& c : contenders) {
    bench::Row r{"first decision, " + c.name + ", median of " + std::to_string(problems), median(c.seconds), "s"};
    if (&c != &contenders.front() && contenders.front().name == "reposer_mpc") r.baseline = "reposer_mpc", r.baseline_value = mpc;
    std::printf("%-70s %7.3f s  (%d found)", r.figure.c_str(), r.value, c.found);
    if (!r.baseline.empty()) std::printf("  %.2f x reposer_mpc", r.value / mpc);
    std::printf("\n");
    rows.push_back(r);
  }
  bench::append_rows(json, "decision", rows);
  return 0;
}
