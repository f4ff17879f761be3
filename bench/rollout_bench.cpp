// What a re-posing decision costs in reposer_mpc's internal model: one rollout (a tip
// push on a box lying in the open, as the search's samples are), and decide() on one
// thread at 40 and at 120 rollouts (the default's 96 and the ensemble's 24), without the
// arm's reach check; the difference between the two over 80 is the cost of a rollout
// inside a decision, the rest its fixed cost. reposer_guided's target (a quarter of
// reposer_mpc's decision time) is weighed against these.
//   exg_bench_rollout [--json PATH] [Google Benchmark flags]
#include <cmath>

#include "bench/gbench.hpp"
#include "bench/rows.hpp"
#include "components/grasping/antipodal.hpp"
#include "components/reposer_mpc/mpc.hpp"
#include "planners/scene_statics.hpp"

using namespace exg;

namespace {

const std::string kScene = EXG_SOURCE_DIR "/models/scene.xml";
const Eigen::Vector3d kSize(0.20, 0.14, 0.04);

// A box lying flat mid-bin, a grid of points over its five faces above the floor.
reposer_mpc::ObjectView lying_box() {
  reposer_mpc::ObjectView box;
  box.pose.translation() = Eigen::Vector3d(0.5, 0.0, 0.01 + kSize.z() / 2);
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

struct Model {
  grasping::GraspModels grasp_models;
  reposer_mpc::InternalModel model{planners::load_scene_statics(kScene),
                                   grasp_models.hand.at(Eigen::Isometry3d::Identity(), 0.0), kSize, {}};
};

Model& model() {
  static Model m;
  return m;
}

// Low on the -x face, into it and 45 degrees up, 15 cm: the search's tipping samples.
void BM_rollout(benchmark::State& state) {
  reposer_mpc::InternalModel::Data d(model().model);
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

void BM_decide(benchmark::State& state) {
  const reposer_mpc::ObjectView box = lying_box();
  Eigen::Isometry3d goal(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()));  // stood on a long side
  goal.translation() = Eigen::Vector3d(0.5, 0.0, 0.01 + kSize.y() / 2);
  reposer_mpc::MpcParams p;
  p.threads = 1;
  p.max_rollouts = static_cast<int>(state.range(0));
  p.rollout.speed_mps = 0.08;
  int rollouts = 0;
  for (auto _ : state) rollouts = reposer_mpc::decide(model().model, box, goal, nullptr, p).rollouts;
  state.counters["rollouts"] = rollouts;
}

}  // namespace

BENCHMARK(BM_rollout)->Unit(benchmark::kMillisecond)->Iterations(20)->UseRealTime();
BENCHMARK(BM_decide)->Arg(40)->Arg(120)->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();

int main(int argc, char** argv) {
  std::string json;
  const auto m = bench::run_benchmarks(argc, argv, 7, json);
  const auto one = bench::median_of(m, "BM_rollout");
  const auto small = bench::median_of(m, "BM_decide/40"), large = bench::median_of(m, "BM_decide/120");
  const double per_rollout = (large.real_ms - small.real_ms) / 80;
  bench::append_rows(json, "rollout",
                     {{"one model rollout (15 cm tip at 0.08 m/s), one thread", one.real_ms, "ms"},
                      {"decide(), 120 rollouts, one thread, no reach check", large.real_ms, "ms",
                       "40 rollouts", small.real_ms},
                      {"a rollout inside a decision ((120 - 40) / 80)", per_rollout, "ms"},
                      {"a decision's fixed cost (40 rollouts less 40 of those)", small.real_ms - 40 * per_rollout,
                       "ms"}});
  return 0;
}
