// How well perception fits the box, against the simulator's ground truth, with
// perfect depth (the baseline) and through a depth sensor model: for each seeded
// episode's start scene, the error of the fitted box's centre, edges and axes. A box
// is "within" when its centre and every edge are within 5 mm and every axis within
// 3 degrees. Ground truth is read here, in a benchmark, never in a decision.
//   exg_bench_box_fit [--seeds 0:200] [--sensor FILE] [--json PATH]
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>

#include "bench/rows.hpp"
#include "components/perception/perception.hpp"
#include "components/sim/cloud.hpp"
#include "components/sim/depth_noise.hpp"
#include "components/sim/world.hpp"

using namespace exg;

namespace {

struct FitError {
  bool failed = false;
  double centre_m = 0, edge_m = 0, angle_deg = 0;
  bool within() const { return !failed && centre_m <= 0.005 && edge_m <= 0.005 && angle_deg <= 3.0; }
};

// Matches each true axis with the fitted axis most parallel to it (a box's axes have
// no sign or order), and compares the edges along matched axes.
FitError compare(const perception::ObjectEstimate& est, const sim::BoxTruth& t) {
  const Eigen::Matrix3d R_true =
      Eigen::Quaterniond(t.quaternion[0], t.quaternion[1], t.quaternion[2], t.quaternion[3]).toRotationMatrix();
  const Eigen::Matrix3d& R_fit = est.box_pose.linear();
  FitError e;
  e.centre_m = (est.box_pose.translation() - Eigen::Vector3d(t.position[0], t.position[1], t.position[2])).norm();
  for (int i = 0; i < 3; ++i) {
    int best = 0;
    double best_dot = 0;
    for (int j = 0; j < 3; ++j) {
      const double d = std::abs(R_true.col(i).dot(R_fit.col(j)));
      if (d > best_dot) best_dot = d, best = j;
    }
    e.angle_deg = std::max(e.angle_deg, std::acos(std::min(1.0, best_dot)) * 180.0 / M_PI);
    e.edge_m = std::max(e.edge_m, std::abs(est.box_size[best] - t.size[i]));
  }
  return e;
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

struct Summary {
  std::vector<FitError> errors;
  int failed = 0, within = 0;
  double share() const { return static_cast<double>(within) / static_cast<double>(errors.size()); }
  std::vector<double> column(double FitError::*field) const {
    std::vector<double> v;
    for (const auto& e : errors)
      if (!e.failed) v.push_back(e.*field);
    return v;
  }
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Perception's box fit against ground truth, perfect depth against a sensor model"};
  std::string seeds = "0:200", sensor_file = EXG_SOURCE_DIR "/bringup/params/depth_sensor.yaml", json;
  app.add_option("--seeds", seeds, "episode seeds, FIRST:END")->capture_default_str();
  app.add_option("--sensor", sensor_file, "the depth sensor model")->capture_default_str()->check(CLI::ExistingFile);
  bool no_register = false;
  app.add_flag("--no-register", no_register, "fuse the cameras as they are, without registering them");
  app.add_option("--json", json, "append the figures as bench rows to this file");
  CLI11_PARSE(app, argc, argv);
  const auto colon = seeds.find(':');
  if (colon == std::string::npos) {
    std::cerr << "--seeds: expected FIRST:END, got '" << seeds << "'\n";
    return 2;
  }
  const uint64_t first = std::stoull(seeds.substr(0, colon)), end = std::stoull(seeds.substr(colon + 1));

  const sim::DepthSensorModel noisy = sim::load_depth_sensor(sensor_file), perfect{.enabled = false};
  sim::World world(EXG_SOURCE_DIR "/models/scene.xml");
  sim::DepthCameras cameras(world.model(), 640, 480);
  Summary by_model[2];
  for (uint64_t seed = first; seed < end; ++seed) {
    world.reset(sim::sample_episode(seed));
    const auto images = cameras.render(world.data());
    for (int m = 0; m < 2; ++m) {
      const sim::DepthSensorModel& model = m == 0 ? perfect : noisy;
      sim::CloudOptions co;
      co.register_cameras = model.miscalibrated() && !no_register;
      const auto cloud = sim::fuse_cloud(sim::sense(images, model, seed, world.time()), co);
      perception::PerceptionParams params;
      std::vector<Eigen::Vector3d> origins;
      for (const auto& o : cloud.camera_origins) origins.emplace_back(o[0], o[1], o[2]);
      params.depth_sigma_m =
          perception::depth_sigma_at_bin(model.enabled ? model.axial_noise_at_1m_m : 0.0, origins, params.bin);
      FitError e;
      try {
        e = compare(perception::estimate_object(cloud.xyz, params), world.box_truth());
      } catch (const perception::PerceptionError& err) {
        e.failed = true;
        std::fprintf(stderr, "seed %llu (%s): %s\n", static_cast<unsigned long long>(seed), m ? "noisy" : "perfect",
                     err.what());
      }
      if (m == 1 && co.register_cameras) {
        std::string moved;
        for (double d : cloud.registration_shift_m) moved += (moved.empty() ? "" : ", ") + std::to_string(1e3 * d).substr(0, 4);
        std::fprintf(stderr, "seed %llu: registration moved the cameras' points by %s mm\n",
                     static_cast<unsigned long long>(seed), moved.c_str());
      }
      by_model[m].errors.push_back(e);
      by_model[m].failed += e.failed;
      by_model[m].within += e.within();
      if (m == 1 && !e.within())
        std::fprintf(stderr, "seed %llu noisy: centre %.1f mm, edge %.1f mm, axes %.2f deg%s\n",
                     static_cast<unsigned long long>(seed), 1e3 * e.centre_m, 1e3 * e.edge_m, e.angle_deg,
                     e.failed ? " (failed)" : "");
    }
    std::fprintf(stderr, "\r%llu/%llu episodes", static_cast<unsigned long long>(seed - first + 1),
                 static_cast<unsigned long long>(end - first));
  }
  std::fprintf(stderr, "\n");

  std::printf("box fit on seeds %s (%s)\n", seeds.c_str(), sensor_file.c_str());
  std::printf("%-8s %8s %8s %10s %10s %10s %10s %10s %10s\n", "depth", "within", "failed", "centre p50", "centre p95",
              "edge p50", "edge p95", "axes p50", "axes p95");
  std::vector<bench::Row> rows;
  for (int m = 0; m < 2; ++m) {
    const Summary& s = by_model[m];
    const auto c = s.column(&FitError::centre_m), e = s.column(&FitError::edge_m), a = s.column(&FitError::angle_deg);
    std::printf("%-8s %7.1f%% %8d %7.1f mm %7.1f mm %7.1f mm %7.1f mm %6.2f deg %6.2f deg\n", m ? "noisy" : "perfect",
                100 * s.share(), s.failed, 1e3 * quantile(c, 0.5), 1e3 * quantile(c, 0.95), 1e3 * quantile(e, 0.5),
                1e3 * quantile(e, 0.95), quantile(a, 0.5), quantile(a, 0.95));
  }
  bench::Row within{"box fit within 5 mm and 3 deg, noisy depth", 100 * by_model[1].share(), "%", "perfect depth",
                    100 * by_model[0].share()};
  within.min = 95;
  within.note = "seeds " + seeds;
  rows.push_back(within);
  rows.push_back({"box fit centre error p95, noisy depth", 1e3 * quantile(by_model[1].column(&FitError::centre_m), 0.95),
                  "mm", "perfect depth", 1e3 * quantile(by_model[0].column(&FitError::centre_m), 0.95)});
  rows.push_back({"box fit edge error p95, noisy depth", 1e3 * quantile(by_model[1].column(&FitError::edge_m), 0.95),
                  "mm", "perfect depth", 1e3 * quantile(by_model[0].column(&FitError::edge_m), 0.95)});
  if (!json.empty()) bench::append_rows(json, "sensor", rows);
  return 0;
}
