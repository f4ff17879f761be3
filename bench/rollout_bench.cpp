// What a re-posing decision costs in reposer_mpc's internal model: one rollout (a tip
// push on a box lying in the open, as the search's samples are), and decide() on one
// thread at 40 and at 120 rollouts (the default's 96 and the ensemble's 24), without the
// arm's reach check; the difference between the two over 80 is the cost of a rollout
// inside a decision, the rest its fixed cost. reposer_guided's target (a quarter of
// reposer_mpc's decision time) is weighed against these.
//
// And what the ensemble's three models cost a decision, compiled or made alike.
//
// Then what a coarser physics step buys and costs: one rollout at each step of
// kSteps, and the pushes a 96-rollout search tried, replayed at that step, against
// where the 2 ms model (the sim's step) left the box. The floor under that
// difference is the 2 ms model itself with the box started 1 mm aside, less than
// perception's error: a rollout cannot be trusted closer than that anyway. Agreement
// here is necessary, not sufficient: a 5 ms step agrees as well as 1 mm of perception
// error does, yet reposer_mpc deciding with it lost boxes in the system (README,
// "A cheaper model step"), so a step is chosen by paired evaluations, not by this.
//   exg_bench_rollout [--json PATH] [Google Benchmark flags]
#include <algorithm>
#include <cmath>
#include <map>
#include <memory>

#include "bench/gbench.hpp"
#include "bench/rows.hpp"
#include "components/grasping/antipodal.hpp"
#include "components/reposer_mpc/mpc.hpp"
#include "planners/scene_statics.hpp"

using namespace exg;

namespace {

const std::string kScene = EXG_SOURCE_DIR "/models/scene.xml";
const Eigen::Vector3d kSize(0.20, 0.14, 0.04);

// A box lying flat mid-bin (or at `y`), a grid of points over its five faces above the floor.
reposer_mpc::ObjectView lying_box(double y = 0.0) {
  reposer_mpc::ObjectView box;
  box.pose.translation() = Eigen::Vector3d(0.5, y, 0.01 + kSize.z() / 2);
  box.size = kSize;
  for (int axis = 0; axis < 3; ++axis)
    for (int sign : {-1, 1}) {
      if (axis == 2 && sign < 0) continue;  // the face on the floor
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      for (int i = -2; i <= 2; ++i)
        for (int j = -2; j <= 2; ++j) {
          Eigen::Vector3d p = Eigen::Vector3d::Zero(), n = Eigen::Vector3d::Zero();
          p(axis) = sign * kSize(axis) / 2;
          p(u) = i * kSize(u) / 5;
          p(v) = j * kSize(v) / 5;
          n(axis) = sign;
          const Eigen::Vector3d w = box.pose * p;
          box.surface.insert(box.surface.end(), {float(w.x()), float(w.y()), float(w.z())});
          box.surface_normals.insert(box.surface_normals.end(), {float(n.x()), float(n.y()), float(n.z())});
        }
    }
  return box;
}

// The goal the decisions aim at: the box stood on a long side.
Eigen::Isometry3d standing_goal(double y = 0.0) {
  Eigen::Isometry3d goal(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()));
  goal.translation() = Eigen::Vector3d(0.5, y, 0.01 + kSize.y() / 2);
  return goal;
}

const int kSteps[] = {2000, 3000, 4000, 5000};  // physics steps compared, microseconds

struct Model {
  explicit Model(double timestep_s)
      : model(planners::load_scene_statics(kScene), grasp_models.hand.at(Eigen::Isometry3d::Identity(), 0.0), kSize,
              {}, timestep_s) {}
  grasping::GraspModels grasp_models;
  reposer_mpc::InternalModel model;
};

// The model at a physics step of `step_us` microseconds (the sim's: 2000).
Model& model(int step_us = 2000) {
  static std::map<int, std::unique_ptr<Model>> models;
  auto& m = models[step_us];
  if (!m) m = std::make_unique<Model>(step_us * 1e-6);
  return *m;
}

// Low on the -x face, into it and 45 degrees up, 15 cm: the search's tipping samples.
void BM_rollout(benchmark::State& state) {
  reposer_mpc::InternalModel::Data d(model(static_cast<int>(state.range(0))).model);
  const reposer_mpc::ObjectView box = lying_box();
  d.start(box.pose, 0.2);
  d.save();
  reposer_mpc::RolloutOptions o;
  o.speed_mps = 0.08;  // the executive's
  const reposer_mpc::PushAction tip{box.pose * Eigen::Vector3d(-kSize.x() / 2, 0, -kSize.z() / 4), -Eigen::Vector3d::UnitX(),
                                    Eigen::Vector3d(0.15 * std::cos(M_PI / 4), 0, 0.15 * std::sin(M_PI / 4))};
  for (auto _ : state) {
    d.restore();
    d.push(tip, o);
  }
}

// The three models of reposer_mpc's ensemble (the nominal one, then a slippery light box
// and a grippy heavy one): each compiled (0), or the others made like the first (1),
// as a decision makes them.
void BM_ensemble_models(benchmark::State& state) {
  const auto statics = planners::load_scene_statics(kScene);
  const auto hand = model().grasp_models.hand.at(Eigen::Isometry3d::Identity(), 0.0);
  reposer_mpc::NominalPhysics slippery, grippy;
  slippery.friction = 0.3;
  slippery.density = 50;
  grippy.friction = 0.8;
  grippy.density = 170;
  for (auto _ : state) {
    std::vector<std::unique_ptr<reposer_mpc::InternalModel>> ensemble;
    ensemble.push_back(std::make_unique<reposer_mpc::InternalModel>(statics, hand, kSize, reposer_mpc::NominalPhysics{}));
    for (const auto& other : {slippery, grippy})
      ensemble.push_back(state.range(0) == 0 ? std::make_unique<reposer_mpc::InternalModel>(statics, hand, kSize, other)
                                             : std::make_unique<reposer_mpc::InternalModel>(*ensemble.front(), other));
    benchmark::DoNotOptimize(ensemble);
  }
}

void BM_decide(benchmark::State& state) {
  const reposer_mpc::ObjectView box = lying_box();
  const Eigen::Isometry3d goal = standing_goal();
  reposer_mpc::MpcParams p;
  p.threads = 1;
  p.max_rollouts = static_cast<int>(state.range(0));
  p.rollout.speed_mps = 0.08;
  int rollouts = 0;
  for (auto _ : state) rollouts = reposer_mpc::decide(model().model, box, goal, nullptr, p).rollouts;
  state.counters["rollouts"] = rollouts;
}

// Where each of `pushes` leaves the box at `step_us`, the box started `shift` aside
// of where the pushes were planned (as a perception error would put it).
std::vector<Eigen::Isometry3d> replay(int step_us, const reposer_mpc::ObjectView& box,
                                      const std::vector<reposer_mpc::Tried>& pushes,
                                      const Eigen::Vector3d& shift = Eigen::Vector3d::Zero()) {
  reposer_mpc::InternalModel::Data d(model(step_us).model);
  Eigen::Isometry3d start = box.pose;
  start.translation() += shift;
  d.start(start, 0.2);
  d.save();
  reposer_mpc::RolloutOptions o;
  o.speed_mps = 0.08;
  std::vector<Eigen::Isometry3d> rests;
  for (const auto& t : pushes) {
    d.restore();
    d.push(t.action, o);
    Eigen::Isometry3d rest = d.box_pose();
    rest.translation() -= shift;
    rests.push_back(rest);
  }
  return rests;
}

struct Difference {
  double median_m = 0, p90_m = 0;
  double same_face = 0;  // share of pushes that leave the box on the same face
};

// How far `rests` are from `reference`, push by push, in goal flow.
Difference difference(const std::vector<Eigen::Isometry3d>& rests, const std::vector<Eigen::Isometry3d>& reference) {
  const reposer_mpc::ObjectView box = lying_box();  // its points in its frame: the same anywhere
  const reposing::ObjectPoints points = reposing::object_points(box.surface, box.pose);
  std::vector<double> flows;
  int same = 0;
  for (std::size_t i = 0; i < rests.size(); ++i) {
    flows.push_back(reposing::goal_flow(points, rests[i], reference[i]));
    // The axis that points up: the face it rests on, up to sign.
    auto up = [](const Eigen::Isometry3d& T) {
      int k = 0;
      for (int j = 1; j < 3; ++j)
        if (std::abs(T.linear()(2, j)) > std::abs(T.linear()(2, k))) k = j;
      return k;
    };
    same += up(rests[i]) == up(reference[i]);
  }
  std::sort(flows.begin(), flows.end());
  const auto at = [&](double q) { return flows[static_cast<std::size_t>(q * static_cast<double>(flows.size() - 1))]; };
  return {at(0.5), at(0.9), static_cast<double>(same) / static_cast<double>(rests.size())};
}

// The fidelity rows: each coarser step and the 1 mm floor against the 2 ms model, on
// the pushes searched for the box mid-bin and for the box lying along a wall (its
// long side 2 mm off the +y wall), where the searched pushes tip it against the wall.
std::vector<bench::Row> fidelity_rows() {
  reposer_mpc::MpcParams p;
  p.threads = 1;
  p.rollout.speed_mps = 0.08;
  p.keep_tried = true;
  const double at_wall = planners::default_scene().bin.half_y - kSize.y() / 2 - 0.002;
  const std::vector<reposer_mpc::ObjectView> boxes{lying_box(), lying_box(at_wall)};
  std::vector<std::vector<reposer_mpc::Tried>> tried;
  for (const auto& box : boxes)
    tried.push_back(reposer_mpc::decide(model().model, box, standing_goal(box.pose.translation().y()), nullptr, p).tried);
  // Every push's end, both boxes in a row.
  auto replay_all = [&](int step_us, const Eigen::Vector3d& shift = Eigen::Vector3d::Zero()) {
    std::vector<Eigen::Isometry3d> rests;
    for (std::size_t b = 0; b < boxes.size(); ++b) {
      const auto r = replay(step_us, boxes[b], tried[b], shift);
      rests.insert(rests.end(), r.begin(), r.end());
    }
    return rests;
  };
  const auto reference = replay_all(kSteps[0]);
  int tipped = 0;  // off the face it lay on: the pushes whose face could differ
  for (const auto& r : reference) tipped += std::abs(r.linear()(2, 2)) < 0.7;
  std::vector<bench::Row> rows{{"searched pushes that tip the box over in the 2 ms model", double(tipped), "pushes"}};
  auto add = [&](const std::string& what, const Difference& d) {
    rows.push_back({what + ": end pose against the 2 ms model, median over " + std::to_string(reference.size()) +
                        " searched pushes", d.median_m * 1e3, "mm"});
    rows.push_back({what + ": p90", d.p90_m * 1e3, "mm"});
    rows.push_back({what + ": pushes that end on the same face", 100 * d.same_face, "%"});
  };
  add("2 ms, box started 1 mm aside (the floor)", difference(replay_all(kSteps[0], Eigen::Vector3d(1, -1, 0).normalized() * 0.001), reference));
  for (std::size_t i = 1; i < std::size(kSteps); ++i)
    add(std::to_string(kSteps[i] / 1000) + " ms step", difference(replay_all(kSteps[i]), reference));
  return rows;
}

}  // namespace

BENCHMARK(BM_rollout)->Arg(kSteps[0])->Arg(kSteps[1])->Arg(kSteps[2])->Arg(kSteps[3])->Unit(benchmark::kMillisecond)->Iterations(20)->UseRealTime();
BENCHMARK(BM_ensemble_models)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(20)->UseRealTime();
BENCHMARK(BM_decide)->Arg(40)->Arg(120)->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();

int main(int argc, char** argv) {
  std::string json;
  const auto m = bench::run_benchmarks(argc, argv, 7, json);
  const auto one = bench::median_of(m, "BM_rollout/" + std::to_string(kSteps[0]));
  const auto small = bench::median_of(m, "BM_decide/40"), large = bench::median_of(m, "BM_decide/120");
  const double per_rollout = (large.real_ms - small.real_ms) / 80;
  bench::append_rows(json, "rollout",
                     {{"one model rollout (15 cm tip at 0.08 m/s), one thread", one.real_ms, "ms"},
                      {"decide(), 120 rollouts, one thread, no reach check", large.real_ms, "ms",
                       "40 rollouts", small.real_ms},
                      {"a rollout inside a decision ((120 - 40) / 80)", per_rollout, "ms"},
                      {"a decision's fixed cost (40 rollouts less 40 of those)", small.real_ms - 40 * per_rollout,
                       "ms"}});
  bench::append_rows(json, "rollout",
                     {{"the ensemble's three models, the other two made like the first", bench::median_of(m, "BM_ensemble_models/1").real_ms,
                       "ms", "each compiled", bench::median_of(m, "BM_ensemble_models/0").real_ms}});
  std::vector<bench::Row> steps;
  for (std::size_t i = 1; i < std::size(kSteps); ++i)
    steps.push_back({"one model rollout at a " + std::to_string(kSteps[i] / 1000) + " ms step",
                     bench::median_of(m, "BM_rollout/" + std::to_string(kSteps[i])).real_ms, "ms", "2 ms step",
                     one.real_ms});
  bench::append_rows(json, "rollout", steps);
  const auto fidelity = fidelity_rows();
  for (const auto& r : fidelity) std::printf("%-100s %8.2f %s\n", r.figure.c_str(), r.value, r.unit.c_str());
  bench::append_rows(json, "rollout", fidelity);
  return 0;
}
