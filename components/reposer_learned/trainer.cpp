#include "components/reposer_learned/trainer.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <thread>

#include <nlohmann/json.hpp>

#include "components/reposer_learned/replay.hpp"

namespace exg::reposer_learned {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

// One environment and the episode it is in.
struct Slot {
  std::unique_ptr<TrainEnv> env;
  bool live = false;
  EpisodeLog log;
};

// What the runtime needs to act as the policy was trained: the observation's and the
// action's settings.
std::string metadata_of(const EnvParams& e) { return policy_metadata({e.observation, e.scale}); }

nlohmann::json to_json(const TrainState& s) {
  return {{"steps", s.steps}, {"episodes", s.episodes}, {"updates", s.updates}, {"tried", s.tried},
          {"next_episode_seed", s.next_episode_seed}, {"seconds", s.seconds}};
}

// reposer_mpc as the demonstrator: `p.demo_budget_s` on one core (one environment each).
reposer_mpc::MpcParams demonstrator(const TrainParams& p, uint64_t seed) {
  reposer_mpc::MpcParams mpc;
  mpc.time_budget_s = p.demo_budget_s;
  mpc.max_rollouts = 0;  // the budget alone, as the demonstrations were made
  mpc.threads = 1;
  mpc.seed = seed;
  return mpc;
}

}  // namespace

bool ended_in_success(const Transition& t, const EnvParams& env) {
  return t.done > 0 && t.reward > -0.5 * env.off_floor_penalty;
}

struct Trainer::Impl {
  TrainParams p;
  fs::path dir;
  std::unique_ptr<Td3> td3;
  TrainState st;
  Replay replay;
  std::vector<Slot> slots;
  std::mt19937_64 rng;
  std::ofstream csv;
  std::deque<EpisodeLog> recent;
  UpdateStats last_update;
  double owed_updates = 0;
  bool pretrain_pending = false;  // demonstrations loaded from a file, not yet learned from

  Impl(const TrainParams& params, const std::string& d) : p(params), dir(d), replay(params.replay, params.demo_share), rng(params.seed) {}

  void write_checkpoint() {
    const fs::path tmp = dir / "checkpoint.pt.tmp";
    td3->save(tmp.string(), metadata_of(p.env));
    fs::rename(tmp, dir / "checkpoint.pt");
    if (p.keep_checkpoints)
      fs::copy_file(dir / "checkpoint.pt", dir / ("checkpoint-" + std::to_string(st.steps) + ".pt"),
                    fs::copy_options::overwrite_existing);
    std::ofstream(dir / "state.json") << to_json(st).dump(1) << "\n";
  }

  void save_demonstrations() const {
    TransitionFileHeader h;
    h.points = p.env.observation.object_points + p.env.observation.background_points;
    h.object_points = p.env.observation.object_points;
    h.demonstrated_steps = st.steps;
    h.next_episode_seed = st.next_episode_seed;
    h.seconds = st.seconds;
    h.settings = metadata_of(p.env);
    save_transitions(p.demos_out, h, replay.all());
  }

  // The transitions of the files `p.demos_in` into the replay; on a fresh run, also
  // the state they stand for (the steps and time that made them, added up), and
  // pretraining is due.
  void load_demonstrations(bool fresh) {
    const std::string settings = metadata_of(p.env);
    int64_t steps = 0, transitions = 0;
    double seconds = 0;
    uint64_t next_seed = 0;
    for (const std::string& file : p.demos_in) {
      TransitionFileHeader h;
      std::vector<Transition> loaded = load_transitions(file, h);
      if (h.settings != settings)
        throw std::runtime_error("the transitions in " + file + " were observed with other settings (" + h.settings +
                                 ") than this run's (" + settings + ")");
      for (Transition& t : loaded) {
        if (p.imitate_successes) t.demo = ended_in_success(t, p.env) ? 1.0f : 0.0f;
        replay.push(std::move(t));
      }
      steps += h.demonstrated_steps;
      transitions += h.transitions;
      seconds += h.seconds;
      next_seed = std::max(next_seed, h.next_episode_seed);
    }
    p.demo_steps = steps;
    if (!fresh) return;
    st.steps = steps;
    st.tried = transitions - static_cast<int64_t>(replay.demonstrations());
    st.seconds = seconds;
    st.next_episode_seed = next_seed;
    pretrain_pending = true;
  }

  void finish_episode(Slot& s) {
    s.live = false;
    s.log.episode = st.episodes++;
    csv << s.log.episode << ',' << s.log.seed << ',' << st.steps << ',' << st.updates << ',' << s.log.steps << ','
        << (s.log.success ? 1 : 0) << ',' << s.log.episode_return << ',' << s.log.initial_flow << ','
        << s.log.final_flow << ',' << s.log.blocked << ',' << (s.log.off_floor ? 1 : 0) << ','
        << last_update.critic_loss << ',' << last_update.q_mean << ',' << st.seconds << '\n';
    csv.flush();
    recent.push_back(s.log);
    if (recent.size() > 100) recent.pop_front();
  }
};

Trainer::Trainer(const TrainParams& params, const std::string& dir, bool resume)
    : impl_(std::make_unique<Impl>(params, dir)) {
  Impl& m = *impl_;
  fs::create_directories(m.dir);
  const fs::path checkpoint = m.dir / "checkpoint.pt", state = m.dir / "state.json", csv = m.dir / "train.csv";
  if (resume) {
    if (!fs::exists(checkpoint) || !fs::exists(state))
      throw std::runtime_error("nothing to resume in " + m.dir.string() + " (no checkpoint.pt and state.json)");
    m.td3 = Td3::load(checkpoint.string(), &m.p.td3);
    const auto j = nlohmann::json::parse(std::ifstream(state));
    m.st.steps = j.at("steps");
    m.st.episodes = j.at("episodes");
    m.st.updates = j.at("updates");
    m.st.tried = j.value("tried", int64_t{0});
    m.st.next_episode_seed = j.at("next_episode_seed");
    m.st.seconds = j.at("seconds");
    m.rng.seed(m.p.seed + static_cast<uint64_t>(m.st.steps));
    m.csv.open(csv, std::ios::app);
  } else {
    if (fs::exists(checkpoint))
      throw std::runtime_error(m.dir.string() + " already holds a training run: resume it or choose another directory");
    m.td3 = std::make_unique<Td3>(m.p.network, m.p.td3, m.p.seed);
    m.st.next_episode_seed = m.p.episode_seed;
    m.csv.open(csv, std::ios::trunc);
    m.csv << "episode,seed,env_steps,updates,steps,success,return,initial_flow,final_flow,blocked,off_floor,"
             "critic_loss,q_mean,seconds\n";
  }
  if (!m.csv) throw std::runtime_error("cannot write " + csv.string());
  if (!m.p.demos_in.empty()) m.load_demonstrations(!resume);
  // The file gets what the replay holds when the demonstrations are done: a search
  // tries up to about 40 pushes per second of its budget (10 in 0.3 s), so the ring
  // must hold them all.
  const int64_t per_step = m.p.learn_tried ? 2 + static_cast<int64_t>(std::ceil(40 * m.p.demo_budget_s)) : 1;
  const int64_t made = m.p.demo_steps * per_step;
  if (!m.p.demos_out.empty() && m.p.replay < made)
    throw std::invalid_argument("--demos-out keeps what the replay holds: --replay " + std::to_string(m.p.replay) +
                                " would drop some of the about " + std::to_string(made) +
                                " transitions the demonstrations make; raise it");
  // One torch thread: with two, an update takes longer here (exg_bench_learned: 544 ms
  // against 366 ms for the default network), torch's and OpenBLAS's threads contending.
  Td3::set_threads(1);
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int envs = m.p.envs > 0 ? m.p.envs : cores;
  for (int i = 0; i < envs; ++i) m.slots.push_back(Slot{std::make_unique<TrainEnv>(m.p.env), false, {}});
}

Trainer::~Trainer() = default;
const TrainState& Trainer::state() const { return impl_->st; }
std::string Trainer::checkpoint_path() const { return (impl_->dir / "checkpoint.pt").string(); }

std::pair<int, std::array<float, 3>> Trainer::choose(const Td3& td3, const Observation& obs, bool explore,
                                                     const TrainParams& p, std::mt19937_64& rng,
                                                     const ClearCheck& clear) {
  const PointScores s = td3.evaluate(obs.features, obs.object_points);
  // Each point's draw weight; a point found blocked gets none and another is drawn.
  std::vector<double> w(s.q.size(), 1.0);
  const float top = *std::max_element(s.q.begin(), s.q.end());
  if (explore)
    for (std::size_t i = 0; i < w.size(); ++i) w[i] = std::exp((s.q[i] - top) / std::max(1e-6, p.temperature));
  std::uniform_real_distribution<double> unit(0, 1);
  int point = 0;
  for (int checks = 0;;) {
    if (!explore) {
      // argmax of Q among the points not found blocked
      double best = -std::numeric_limits<double>::infinity();
      for (std::size_t i = 0; i < w.size(); ++i)
        if (w[i] > 0 && s.q[i] > best) best = s.q[i], point = static_cast<int>(i);
    } else if (unit(rng) < p.epsilon) {
      std::vector<double> open(w.size());
      for (std::size_t i = 0; i < w.size(); ++i) open[i] = w[i] > 0 ? 1 : 0;
      point = std::discrete_distribution<int>(open.begin(), open.end())(rng);
    } else {
      point = std::discrete_distribution<int>(w.begin(), w.end())(rng);
    }
    if (!clear || clear(point, s.motion[static_cast<std::size_t>(point)])) break;
    w[static_cast<std::size_t>(point)] = 0;
    if (++checks >= p.clear_checks || std::all_of(w.begin(), w.end(), [](double v) { return v <= 0; })) break;
  }
  std::array<float, 3> motion = s.motion[static_cast<std::size_t>(point)];
  if (!explore) return {point, motion};
  std::normal_distribution<float> noise(0, static_cast<float>(p.motion_noise));
  for (auto& v : motion) v = std::clamp(v + noise(rng), -1.0f, 1.0f);
  return {point, motion};
}

EnvEvaluation evaluate_in_env(const Td3* policy, const TrainParams& p, uint64_t first_seed, int episodes,
                              const std::function<void(int)>& on_episode, const EnvEvaluationOptions& options) {
  TrainEnv env(p.env);
  std::mt19937_64 rng(p.seed);
  EnvEvaluation e;
  for (uint64_t seed = first_seed; e.episodes < episodes; ++seed) {
    if (!env.reset(seed)) continue;
    e.initial_flow += env.observation().goal_flow;
    StepResult r;
    do {
      std::pair<int, std::array<float, 3>> a;
      if (!policy || options.at_demonstrated_points) {
        const auto demo = env.demonstration(demonstrator(p, seed * 16 + static_cast<uint64_t>(env.steps())));
        a = demo ? *demo : std::make_pair(0, std::array<float, 3>{0, 0, 0});
        if (policy)
          a.second = policy->evaluate(env.observation().features, env.observation().object_points)
                         .motion[static_cast<std::size_t>(a.first)];
      } else {
        a = Trainer::choose(*policy, env.observation(), options.sampled, p, rng,
                            [&](int point, const std::array<float, 3>& motion) { return env.clear(point, motion); });
      }
      r = env.step(a.first, a.second);
      e.blocked += r.outcome == "blocked";
    } while (!r.done);
    e.final_flow += r.goal_flow;
    e.successes += r.success;
    e.graspable += r.graspable;
    ++e.episodes;
    if (on_episode) on_episode(e.episodes);
  }
  if (e.episodes > 0) {
    e.initial_flow /= e.episodes;
    e.final_flow /= e.episodes;
    e.blocked /= e.episodes;
  }
  return e;
}

ImitationEvaluation evaluate_imitation(const Td3& policy, const std::vector<Transition>& demonstrations,
                                       int object_points) {
  ImitationEvaluation e;
  std::vector<double> errors, ranks;
  double squared = 0;
  for (const Transition& t : demonstrations) {
    if (t.demo <= 0) continue;
    const PointScores s = policy.evaluate(t.obs, object_points);
    const auto best = static_cast<std::size_t>(std::max_element(s.q.begin(), s.q.end()) - s.q.begin());
    const auto at = [&](std::size_t i) {
      return Eigen::Vector3f(t.obs[i * kFeatures + kPositionFeature], t.obs[i * kFeatures + kPositionFeature + 1],
                             t.obs[i * kFeatures + kPositionFeature + 2]);
    };
    const auto demo = static_cast<std::size_t>(t.point);
    errors.push_back((at(best) - at(demo)).norm());
    const float q_demo = s.q[demo];
    ranks.push_back(static_cast<double>(std::count_if(s.q.begin(), s.q.end(), [&](float q) { return q > q_demo; })) /
                    static_cast<double>(s.q.size()));
    for (int k = 0; k < 3; ++k) squared += std::pow(s.motion[demo][static_cast<std::size_t>(k)] - t.action[static_cast<std::size_t>(k)], 2);
    ++e.states;
  }
  if (e.states == 0) return e;
  const auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  e.point_within_3cm = static_cast<double>(std::count_if(errors.begin(), errors.end(), [](double d) { return d < 0.03; })) /
                       e.states;
  e.median_point_error_m = median(errors);
  e.demo_point_rank = median(ranks);
  e.motion_rms = std::sqrt(squared / (3.0 * e.states));
  return e;
}

void Trainer::run(const std::function<void(const TrainProgress&)>& on_progress, const std::function<bool()>& stop) {
  Impl& m = *impl_;
  auto last = Clock::now();
  int64_t next_checkpoint = (m.st.steps / m.p.checkpoint_every + 1) * m.p.checkpoint_every;
  std::uniform_real_distribution<float> uniform(-1, 1);
  const int O = m.p.env.observation.object_points;
  const int N = O + m.p.env.observation.background_points;
  auto report = [&] {
    if (!on_progress) return;
    TrainProgress pr;
    pr.state = m.st;
    for (const auto& e : m.recent) {
      pr.recent_success += e.success;
      pr.recent_return += e.episode_return;
    }
    if (!m.recent.empty()) {
      pr.recent_success /= static_cast<double>(m.recent.size());
      pr.recent_return /= static_cast<double>(m.recent.size());
    }
    pr.critic_loss = m.last_update.critic_loss;
    pr.q_mean = m.last_update.q_mean;
    on_progress(pr);
  };
  auto learn = [&] {
    m.last_update = m.td3->update(m.replay.sample(m.p.batch, N, O, m.rng));
    ++m.st.updates;
  };
  // Training time: every second of run() counts, pretraining included.
  auto tick = [&] {
    const auto now = Clock::now();
    m.st.seconds += std::chrono::duration<double>(now - last).count();
    last = now;
  };
  auto pretrain = [&] {
    for (int64_t k = 0; k < m.p.pretrain_updates && !(stop && stop()); ++k) {
      learn();
      if (k % 20 == 0) report();
      // The policy as pretraining goes, to see when more updates stop helping.
      if (m.p.keep_checkpoints && (k + 1) % 1000 == 0)
        m.td3->save((m.dir / ("checkpoint-pretrain-" + std::to_string(k + 1) + ".pt")).string(),
                    metadata_of(m.p.env));
    }
  };
  if (m.pretrain_pending && m.replay.size() >= static_cast<std::size_t>(m.p.batch)) pretrain();
  m.pretrain_pending = false;
  tick();
  while (m.st.steps < m.p.steps && !(stop && stop())) {
    for (Slot& s : m.slots) {
      if (s.live) continue;
      while (!s.env->reset(m.st.next_episode_seed)) ++m.st.next_episode_seed;
      s.log = EpisodeLog{};
      s.log.seed = m.st.next_episode_seed++;
      s.log.initial_flow = s.env->observation().goal_flow;
      s.live = true;
    }
    // Actions from the policy (torch, here), then the physics of all slots at once;
    // demonstrations are decided beside the physics, each slot on its own core (a
    // random action stands in where the decision finds nothing).
    const bool demo = m.st.steps < m.p.demo_steps;
    std::vector<std::pair<int, std::array<float, 3>>> actions;
    std::vector<std::vector<float>> before;
    for (Slot& s : m.slots) {
      const Observation& obs = s.env->observation();
      before.push_back(obs.features);
      if (m.st.steps < m.p.demo_steps + m.p.random_steps)
        actions.push_back({std::uniform_int_distribution<int>(0, obs.object_points - 1)(m.rng),
                           {uniform(m.rng), uniform(m.rng), uniform(m.rng)}});
      else
        actions.push_back(choose(*m.td3, obs, true, m.p, m.rng,
                                 [&](int point, const std::array<float, 3>& motion) { return s.env->clear(point, motion); }));
    }
    std::vector<StepResult> results(m.slots.size());
    std::vector<char> demonstrated(m.slots.size(), 0);
    std::vector<std::vector<TriedStep>> tried(m.slots.size());
    {
      auto act = [&](std::size_t i) {
        Slot& s = m.slots[i];
        if (demo) {
          const auto mpc = demonstrator(m.p, m.p.seed + static_cast<uint64_t>(m.st.steps) * m.slots.size() + i);
          if (const auto a = s.env->demonstration(mpc, m.p.learn_tried ? &tried[i] : nullptr))
            actions[i] = *a, demonstrated[i] = 1;
        }
        results[i] = s.env->step(actions[i].first, actions[i].second);
      };
      std::vector<std::thread> workers;
      for (std::size_t i = 1; i < m.slots.size(); ++i) workers.emplace_back(act, i);
      act(0);
      for (auto& w : workers) w.join();
    }
    for (std::size_t i = 0; i < m.slots.size(); ++i) {
      Slot& s = m.slots[i];
      const StepResult& r = results[i];
      Transition t;
      t.obs = std::move(before[i]);
      t.next = s.env->observation().features;
      t.point = actions[i].first;
      t.action = actions[i].second;
      t.reward = static_cast<float>(r.reward);
      // Running out of steps is not an end of the task: only success and leaving the
      // floor stop the value from counting what would come next.
      t.done = (r.success || r.outcome == "off_floor") ? 1.0f : 0.0f;
      t.demo = demonstrated[i];
      if (m.p.imitate_successes) t.demo = demonstrated[i] && r.success ? 1.0f : 0.0f;
      // The search's other trials from the same state: transitions, not demonstrations.
      for (TriedStep& k : tried[i]) {
        Transition u;
        u.obs = t.obs;
        u.next = std::move(k.next);
        u.point = k.point;
        u.action = k.motion;
        u.reward = static_cast<float>(k.result.reward);
        u.done = (k.result.success || k.result.outcome == "off_floor") ? 1.0f : 0.0f;
        if (m.p.imitate_successes) u.demo = k.result.success ? 1.0f : 0.0f;
        m.replay.push(std::move(u));
        ++m.st.tried;
      }
      m.replay.push(std::move(t));
      ++m.st.steps;
      ++s.log.steps;
      s.log.episode_return += r.reward;
      s.log.final_flow = r.goal_flow;
      s.log.success = r.success;
      s.log.blocked += r.outcome == "blocked";
      s.log.off_floor = r.outcome == "off_floor";
      if (r.done) m.finish_episode(s);
    }
    if (demo && m.st.steps >= m.p.demo_steps) {
      if (!m.p.demos_out.empty()) {
        tick();
        m.save_demonstrations();
      }
      if (m.replay.size() >= static_cast<std::size_t>(m.p.batch)) pretrain();
    }
    m.owed_updates += m.p.updates_per_step * static_cast<double>(m.slots.size());
    while (m.owed_updates >= 1 && m.replay.size() >= static_cast<std::size_t>(m.p.batch)) {
      learn();
      m.owed_updates -= 1;
    }
    tick();
    if (m.st.steps >= next_checkpoint) {
      m.write_checkpoint();
      next_checkpoint += m.p.checkpoint_every;
    }
    report();
  }
  m.write_checkpoint();
}

}  // namespace exg::reposer_learned
