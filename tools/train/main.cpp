// exg_train (also `exg train`): trains reposer_learned's TD3 policy in the headless
// environment, one per core, with a progress bar, a CSV log, a learning-curve PNG
// (gnuplot), checkpoints and --resume. The trained policy is the checkpoint in the
// output directory; copy it to models/policies/ with the command that made it.
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <deque>
#include <iostream>
#include <sstream>
#include <vector>

#include <CLI/CLI.hpp>

#include "components/reposer_learned/trainer.hpp"
#include "components/sim/episode.hpp"
#include "planners/gripper_facts.hpp"

namespace {

volatile std::sig_atomic_t g_stop = 0;

// The start of a gnuplot script drawing `png` from a CSV file, success on the y axis.
void gnuplot_preamble(std::ostream& gp, const std::string& png) {
  gp << "set terminal pngcairo size 900,500 noenhanced\n"
     << "set output '" << png << "'\n"
     << "set datafile separator ','\n"
     << "set key bottom right\nset grid\n"
     << "set ylabel 'success, last 100 episodes'\nset yrange [0:1]\n";
}

// Runs a gnuplot script; false (and a word on stderr) when gnuplot fails.
bool gnuplot(const std::string& script, const std::string& log) {
  const std::string cmd = "gnuplot '" + script + "' 2>'" + log + "'";
  if (std::system(cmd.c_str()) == 0) return true;
  std::cerr << "exg train: no plot (gnuplot failed; see " << log << ")\n";
  return false;
}

// The learning curve: success over the last 100 episodes and the mean return, against
// environment steps, from train.csv (to curve.csv, then gnuplot draws curve.png).
void plot(const std::string& dir) {
  std::ifstream in(dir + "/train.csv");
  std::ofstream curve(dir + "/curve.csv");
  curve << "env_steps,success_last_100,return_last_100,minutes\n";
  std::string line;
  std::getline(in, line);  // the header
  std::deque<std::pair<double, double>> window;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string v; std::getline(ss, v, ',');) f.push_back(v);
    if (f.size() < 14) continue;
    window.emplace_back(std::stod(f[5]), std::stod(f[6]));
    if (window.size() > 100) window.pop_front();
    double success = 0, ret = 0;
    for (const auto& [s, r] : window) {
      success += s;
      ret += r;
    }
    const auto n = static_cast<double>(window.size());
    curve << f[2] << ',' << success / n << ',' << ret / n << ',' << std::stod(f[13]) / 60 << '\n';
  }
  curve.close();
  std::ofstream gp(dir + "/curve.gp");
  gnuplot_preamble(gp, dir + "/curve.png");
  gp << "set xlabel 'environment steps'\n"
     << "set y2label 'return, last 100 episodes'\nset ytics nomirror\nset y2tics\n"
     << "set title 'reposer_learned: TD3 training in " << dir << "'\n"
     << "plot '" << dir << "/curve.csv' every ::1 using 1:2 with lines lw 2 title 'success', "
     << "'' every ::1 using 1:3 axes x1y2 with lines title 'return'\n";
  gp.close();
  gnuplot(dir + "/curve.gp", dir + "/gnuplot.log");
}

// This run's success beside other runs' (their curve.csv), in compare.png, against
// training time (runs with and without demonstrations, on the budget that counts) or
// environment steps (runs of one recipe under different seeds, whose times depend on
// what else the machine ran).
void plot_comparison(const std::string& dir, const std::vector<std::string>& others, bool by_steps) {
  std::ofstream gp(dir + "/compare.gp");
  gnuplot_preamble(gp, dir + "/compare.png");
  const char* x = by_steps ? "1" : "4";
  gp << "set xlabel '" << (by_steps ? "environment steps" : "training time, minutes (2 cores)") << "'\n"
     << "set title 'reposer_learned: success (a grasp fits, or goal flow under 3 cm) during training'\n"
     << "plot '" << dir << "/curve.csv' every ::1 using " << x << ":2 with lines lw 2 title '" << dir << "'";
  for (const auto& o : others)
    gp << ", '" << o << "/curve.csv' every ::1 using " << x << ":2 with lines lw 2 title '" << o << "'";
  gp << "\n";
  gp.close();
  gnuplot(dir + "/compare.gp", dir + "/gnuplot.log");
}

}  // namespace

int main(int argc, char** argv) {
  using exg::reposer_learned::TrainParams;
  TrainParams p;
  std::string out = "out/train";
  bool resume = false, plot_only = false;
  std::vector<std::string> compare;
  std::string compare_by = "minutes";
  std::string evaluate;
  uint64_t eval_seed = 5000;  // the validation seeds the checkpoints are chosen on
  int eval_episodes = 50;
  bool at_demonstrated = false, sampled = false;
  std::string imitation;
  CLI::App app{"exg train: trains reposer_learned's TD3 point policy (HACMan) in the headless environment.\n"
               "Writes OUT/train.csv (a line per episode), OUT/checkpoint.pt and OUT/state.json (every\n"
               "--checkpoint-every steps and at the end; Ctrl-C checkpoints and stops), OUT/curve.png."};
  app.add_option("--out", out, "output directory")->capture_default_str();
  app.add_flag("--resume", resume, "go on from OUT's checkpoint (the replay buffer starts empty)");
  app.add_option("--evaluate", evaluate,
                 "no training: act greedily with this checkpoint (or 'mpc': the demonstrator, --demo-budget each) "
                 "in the training environment for --eval-episodes from --eval-seed, and say how it did");
  app.add_option("--eval-seed", eval_seed,
                 "first seed of --evaluate: the validation seeds (the benchmark is 0-199, training from --episode-seed)")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  app.add_option("--eval-episodes", eval_episodes, "episodes of --evaluate")->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_flag("--at-demonstrated-points", at_demonstrated,
               "with --evaluate CHECKPOINT: act at the demonstrator's point with the policy's motion there");
  app.add_flag("--sampled", sampled,
               "with --evaluate CHECKPOINT: the contact point drawn from softmax(Q / --temperature) (with --epsilon "
               "and --motion-noise, as in training) instead of argmax Q");
  app.add_option("--imitation", imitation,
                 "with --evaluate CHECKPOINT: how closely it imitates this file's demonstrations (--demos-out), "
                 "without stepping the environment")
      ->check(CLI::ExistingFile);
  app.add_flag("--plot", plot_only, "only draw OUT's curve (and --compare) from its train.csv, no training");
  app.add_option("--compare", compare, "other runs' directories: OUT/compare.png has their success beside OUT's, "
                                       "against --compare-by");
  app.add_option("--compare-by", compare_by,
                 "x axis of compare.png: 'minutes' of training (recipes on one budget) or environment 'steps' "
                 "(one recipe, several --seed)")
      ->capture_default_str()->check(CLI::IsMember({"minutes", "steps"}));
  app.add_option("--steps", p.steps, "environment steps in all")->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--envs", p.envs, "environments stepping at once (0: one per core)")->capture_default_str();
  app.add_option("--batch", p.batch, "TD3 batch size")->capture_default_str()->check(CLI::Range(1, 4096));
  app.add_option("--updates-per-step", p.updates_per_step, "learner updates per environment step")
      ->capture_default_str()->check(CLI::Range(0.0, 64.0));
  app.add_option("--demo-steps", p.demo_steps,
                 "steps acted by reposer_mpc first, kept as demonstrations (see --bc-weight)")->capture_default_str();
  app.add_option("--demo-budget", p.demo_budget_s, "seconds of reposer_mpc search per demonstrated step")
      ->capture_default_str()->check(CLI::Range(0.01, 60.0));
  app.add_flag("--learn-tried", p.learn_tried,
               "also learn from every push the demonstrations' searches rolled out (transitions, not demonstrations)");
  app.add_option("--pretrain-updates", p.pretrain_updates,
                 "learner updates on the demonstrations once they are done, before the policy acts")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  app.add_option("--bc-weight", p.td3.bc_weight, "pull of the actor towards demonstrated motions (TD3+BC)")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  app.add_option("--actor-q-weight", p.td3.actor_q_weight,
                 "weight of the critic's Q in the actor's loss (0 with --bc-weight: the actor by BC alone)")
      ->capture_default_str();
  app.add_option("--demos-out", p.demos_out,
                 "write the demonstrations (and with --learn-tried their searches' trials) to this file once done")
      ->capture_default_str();
  app.add_option("--demos", p.demos_in,
                 "start from files --demos-out wrote instead of demonstrating (their steps and time add up and count; "
                 "give files made from distinct --episode-seed)")
      ->check(CLI::ExistingFile);
  app.add_flag("--imitate-successes", p.imitate_successes,
               "only demonstrated or tried transitions that ended in success teach as demonstrations (BC, margin)");
  app.add_option("--demo-share", p.demo_share, "share of each batch drawn from the demonstrations (0: as kept)")
      ->capture_default_str()->check(CLI::Range(0.0, 1.0));
  app.add_option("--margin-weight", p.td3.margin_weight,
                 "weight of the critics' large-margin term on demonstrations (DQfD): it teaches the point choice")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  app.add_option("--margin", p.td3.margin, "Q by which other points should score below a demonstrated one")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  app.add_option("--random-steps", p.random_steps, "uniformly random actions after any demonstrations")
      ->capture_default_str();
  app.add_option("--epsilon", p.epsilon, "share of the policy's contact points drawn uniformly while exploring")
      ->capture_default_str()->check(CLI::Range(0.0, 1.0));
  app.add_option("--temperature", p.temperature, "of the softmax over Q the policy's contact point is drawn from")
      ->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--motion-noise", p.motion_noise, "standard deviation of the noise on the actor's motion while exploring")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  app.add_option("--replay", p.replay, "transitions kept")->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--checkpoint-every", p.checkpoint_every, "environment steps between checkpoints")
      ->capture_default_str()->check(CLI::PositiveNumber);
  app.add_flag("--keep-checkpoints", p.keep_checkpoints, "also keep every checkpoint as OUT/checkpoint-STEPS.pt, and one every 1000 pretraining updates "
                "(OUT/checkpoint-pretrain-UPDATES.pt)");
  app.add_option("--seed", p.seed, "the learner's seed")->capture_default_str();
  app.add_option("--episode-seed", p.episode_seed, "first benchmark seed trained on")
      ->capture_default_str();
  app.add_option("--hidden", p.network.hidden, "per-point feature width")->capture_default_str();
  app.add_option("--global", p.network.global, "global feature width")->capture_default_str();
  app.add_option("--length-unit", p.network.length_unit_m, "metres per unit of the network's position and flow inputs")
      ->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--actor-lr", p.td3.actor_lr, "the actor's Adam learning rate")->capture_default_str();
  app.add_option("--critic-lr", p.td3.critic_lr, "the critics' Adam learning rate")->capture_default_str();
  app.add_option("--actor-start", p.td3.actor_start, "critic updates before the actor's first")->capture_default_str();
  bool goal_flow_only = false;
  app.add_flag("--goal-flow-only", goal_flow_only,
               "episodes succeed only by goal flow under 3 cm, not also where a grasp fits (and the demonstrator "
               "gets no bonus for graspable ends)");
  app.add_option("--object-points", p.env.observation.object_points, "object points per observation")->capture_default_str();
  app.add_option("--background-points", p.env.observation.background_points, "background points per observation")->capture_default_str();
  std::string ranges_file;
  app.add_option("--ranges", ranges_file,
                 "the boxes and physics to train (and --evaluate) on: a file of the sim's ranges as "
                 "bringup/params/variations/ holds them (the sim's defaults where it names none)")
      ->check(CLI::ExistingFile);
  std::string gripper_file = exg::planners::kGripperFile;
  app.add_option("--gripper-file", gripper_file, "the gripper's facts (stroke, grip force, pad friction)")
      ->capture_default_str()
      ->check(CLI::ExistingFile);
  CLI11_PARSE(app, argc, argv);
  try {
    p.env.gripper = exg::planners::load_gripper_facts(gripper_file);
    p.env.ranges = exg::sim::load_episode_ranges(ranges_file);
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
  p.env.end_when_graspable = !goal_flow_only;

  if (!evaluate.empty()) {
    try {
      std::unique_ptr<exg::reposer_learned::Td3> policy;
      if (evaluate != "mpc") {
        policy = exg::reposer_learned::Td3::load(evaluate);
        const auto settings = exg::reposer_learned::policy_settings(policy->metadata());
        p.env.observation = settings.observation;
        p.env.scale = settings.scale;
      }
      exg::reposer_learned::Td3::set_threads(1);
      if (!imitation.empty()) {
        if (!policy) throw std::runtime_error("--imitation measures a checkpoint, not the demonstrator");
        exg::reposer_learned::TransitionFileHeader h;
        const auto demos = exg::reposer_learned::load_transitions(imitation, h);
        if (h.object_points != p.env.observation.object_points ||
            h.points != p.env.observation.object_points + p.env.observation.background_points)
          throw std::runtime_error(imitation + " was observed with other point counts than the checkpoint");
        const auto m = exg::reposer_learned::evaluate_imitation(*policy, demos, h.object_points);
        std::printf("%s on %d demonstrated states of %s: argmax-Q point within 3 cm of the demonstrated one %.0f%%, "
                    "median %.1f cm off; the demonstrated point's median rank %.0f%% from the top; "
                    "motion there %.2f RMS per component off\n",
                    evaluate.c_str(), m.states, imitation.c_str(), 100 * m.point_within_3cm,
                    100 * m.median_point_error_m, 100 * m.demo_point_rank, m.motion_rms);
        return 0;
      }
      const auto e = exg::reposer_learned::evaluate_in_env(
          policy.get(), p, eval_seed, eval_episodes,
          [&](int done) { std::fprintf(stderr, "\r%d/%d episodes", done, eval_episodes); },
          {at_demonstrated, sampled});
      std::fprintf(stderr, "\n");
      std::printf("%s in the training environment, seeds from %llu: success %d/%d (%d where a grasp fits, the "
                  "rest goal flow under %.0f cm), mean goal flow %.3f -> %.3f m, %.2f blocked pushes per episode\n",
                  evaluate == "mpc" ? "the demonstrator (reposer_mpc)"
                  : at_demonstrated ? (evaluate + " at the demonstrator's points").c_str()
                  : sampled         ? (evaluate + ", its points drawn from softmax(Q / T)").c_str()
                                    : evaluate.c_str(),
                  static_cast<unsigned long long>(eval_seed), e.successes, e.episodes, e.graspable,
                  100 * p.env.success_flow_m, e.initial_flow, e.final_flow, e.blocked);
    } catch (const std::exception& ex) {
      std::cerr << "error: " << ex.what() << "\n";
      return 1;
    }
    return 0;
  }
  auto draw = [&] {
    plot(out);
    for (const auto& o : compare) plot(o);
    if (!compare.empty()) plot_comparison(out, compare, compare_by == "steps");
  };
  if (plot_only) {
    if (!std::filesystem::exists(out + "/train.csv")) {
      std::cerr << "error: " << out << " holds no train.csv to plot\n";
      return 1;
    }
    draw();
    return 0;
  }
  std::signal(SIGINT, [](int) { g_stop = 1; });
  try {
    exg::reposer_learned::Trainer trainer(p, out, resume);
    trainer.run(
        [&, shown = std::chrono::steady_clock::time_point{}](const exg::reposer_learned::TrainProgress& pr) mutable {
          const auto now = std::chrono::steady_clock::now();
          if (pr.state.steps < p.steps && now - shown < std::chrono::milliseconds(500)) return;
          shown = now;
          const double done = static_cast<double>(pr.state.steps) / static_cast<double>(p.steps);
          const int width = 30, filled = static_cast<int>(width * std::min(1.0, done));
          std::fprintf(stderr, "\r[%s%s] %lld/%lld steps  %lld episodes  %lld updates  success %.0f%% (last 100)  return %.2f  Q %.2f  %.0f s   ",
                       std::string(static_cast<std::size_t>(filled), '#').c_str(),
                       std::string(static_cast<std::size_t>(width - filled), '.').c_str(),
                       static_cast<long long>(pr.state.steps), static_cast<long long>(p.steps),
                       static_cast<long long>(pr.state.episodes), static_cast<long long>(pr.state.updates),
                       100 * pr.recent_success, pr.recent_return, pr.q_mean,
                       pr.state.seconds);
        },
        [] { return g_stop != 0; });
    std::fprintf(stderr, "\n");
    draw();
    std::printf("%lld steps, %lld episodes, %lld updates in %.0f s; checkpoint %s\n",
                static_cast<long long>(trainer.state().steps), static_cast<long long>(trainer.state().episodes),
                static_cast<long long>(trainer.state().updates), trainer.state().seconds,
                trainer.checkpoint_path().c_str());
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
