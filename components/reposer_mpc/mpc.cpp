#include "components/reposer_mpc/mpc.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <thread>

#include "planners/primitives.hpp"

namespace exg::reposer_mpc {

namespace {

using Clock = std::chrono::steady_clock;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kOffTheFloor = 1.0;  // m of goal flow: worse than any pose in the bin

// Contact candidates in the box's frame, so later pushes of a sequence move with it.
struct Surface {
  std::vector<Eigen::Vector3d> point, normal;
};

struct LocalAction {
  int point = 0;
  Eigen::Vector3d motion = Eigen::Vector3d::Zero();  // world frame
};

struct Candidate {
  std::vector<LocalAction> actions;
  double cost = kInf;
  double flow = kInf;  // goal flow at the predicted rest
  bool on_floor = false;
  bool graspable = false;
  Eigen::Isometry3d rest = Eigen::Isometry3d::Identity();
};

Surface make_surface(const ObjectView& o, int max_points) {
  Surface s;
  const std::size_t n = std::min(o.surface.size(), o.surface_normals.size()) / 3;
  if (n == 0 || max_points <= 0) return s;
  const std::size_t stride = std::max<std::size_t>(1, n / static_cast<std::size_t>(max_points));
  const Eigen::Isometry3d X_BW = o.pose.inverse();  // the surface in the box's frame
  for (std::size_t i = 0; i < n; i += stride) {
    const Eigen::Vector3d p_W(o.surface[3 * i], o.surface[3 * i + 1], o.surface[3 * i + 2]);
    const Eigen::Vector3d n_W(o.surface_normals[3 * i], o.surface_normals[3 * i + 1], o.surface_normals[3 * i + 2]);
    // The face on the floor cannot be touched.
    if (!p_W.allFinite() || !n_W.allFinite() || n_W.norm() < 0.5 || n_W.normalized().z() < -0.5) continue;
    s.point.push_back(X_BW * p_W);
    s.normal.push_back(X_BW.linear() * n_W.normalized());
  }
  return s;
}

// A push on the box's surface, from its frame to the world's with the box at X_WB.
PushAction to_world(const Surface& s, const LocalAction& a, const Eigen::Isometry3d& X_WB) {
  return {X_WB * s.point[a.point], X_WB.linear() * s.normal[a.point], a.motion};
}

class Sampler {
 public:
  Sampler(const Surface& s, const Eigen::Isometry3d& pose, const MpcParams& p)
      : s_(s), pose_(pose), p_(p), rng_(p.seed) {
    // Side points in the lower half of the box, as it lies now.
    for (std::size_t i = 0; i < s_.point.size(); ++i) {
      const Eigen::Vector3d n = pose_.linear() * s_.normal[i];
      if (std::abs(n.z()) < 0.3 && (pose_ * s_.point[i]).z() < pose_.translation().z()) low_sides_.push_back(static_cast<int>(i));
    }
  }

  // Half of the fresh samples are tipping pushes: low on a side, into it and upwards,
  // so the pad's friction lifts that side (the pushes that stand boxes up are rare
  // among uniform samples). The rest are any push into the surface.
  LocalAction fresh() {
    std::uniform_real_distribution<double> u(0, 1);
    if (u(rng_) < 0.5 && !low_sides_.empty()) {
      LocalAction a;
      a.point = low_sides_[std::uniform_int_distribution<std::size_t>(0, low_sides_.size() - 1)(rng_)];
      Eigen::Vector3d into = -(pose_.linear() * s_.normal[a.point]);
      into.z() = 0;
      const double yaw = (u(rng_) - 0.5) * M_PI / 3, lift = (10 + 60 * u(rng_)) * M_PI / 180;
      const Eigen::Vector3d h = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * into.normalized();
      const double len = p_.min_push_m + (0.4 + 0.6 * u(rng_)) * (p_.max_push_m - p_.min_push_m);
      a.motion = clamp((std::cos(lift) * h + std::sin(lift) * Eigen::Vector3d::UnitZ()) * len);
      return a;
    }
    LocalAction a;
    a.point = std::uniform_int_distribution<int>(0, static_cast<int>(s_.point.size()) - 1)(rng_);
    // Mostly into the surface, with any sideways or vertical part.
    const Eigen::Vector3d into = -(pose_.linear() * s_.normal[a.point]);
    a.motion = clamp((into + 0.9 * unit()).normalized() * length());
    return a;
  }

  // Near `elite`: a contact within `radius` of its contact, a motion within `sigma`.
  LocalAction near(const LocalAction& elite, double radius, double sigma) {
    LocalAction a = elite;
    for (int tries = 0; tries < 30; ++tries) {
      const int i = std::uniform_int_distribution<int>(0, static_cast<int>(s_.point.size()) - 1)(rng_);
      if ((s_.point[i] - s_.point[elite.point]).norm() <= radius) {
        a.point = i;
        break;
      }
    }
    std::normal_distribution<double> g(0.0, sigma);
    a.motion = clamp(elite.motion + Eigen::Vector3d(g(rng_), g(rng_), g(rng_)));
    return a;
  }

  // Keeps the end of the push above the floor: the fingertips cannot go through it.
  LocalAction above_floor(LocalAction a) const {
    const Eigen::Vector3d c = pose_ * s_.point[a.point];
    const double start_z = planners::push_contact_tcp(c, a.motion).translation().z();
    a.motion.z() = std::max(a.motion.z(), planners::lowest_push_tcp_z() - start_z);
    return a;
  }

 private:
  Eigen::Vector3d unit() {
    std::normal_distribution<double> g;
    Eigen::Vector3d v(g(rng_), g(rng_), g(rng_));
    return v.norm() > 1e-9 ? v.normalized() : Eigen::Vector3d::UnitX();
  }
  double length() { return std::uniform_real_distribution<double>(p_.min_push_m, p_.max_push_m)(rng_); }
  Eigen::Vector3d clamp(const Eigen::Vector3d& m) const {
    const double l = m.norm();
    if (l < 1e-9) return Eigen::Vector3d(p_.min_push_m, 0, 0);
    return m * (std::clamp(l, p_.min_push_m, p_.max_push_m) / l);
  }

  const Surface& s_;
  std::vector<int> low_sides_;
  Eigen::Isometry3d pose_;
  const MpcParams& p_;
  std::mt19937_64 rng_;
};

}  // namespace

Decision decide(const InternalModel& model, const ObjectView& object, const Eigen::Isometry3d& goal,
                const ReachCheck& reachable, const MpcParams& p, const ClearCheck& clear,
                const GraspCheck& graspable) {
  const auto t0 = Clock::now();
  // Without a time budget the search is bounded by counts alone (rollouts, reach
  // checks), so a decision is a function of its inputs and seed, whatever the load.
  const bool clocked = p.time_budget_s > 0;
  if (!clocked && p.max_rollouts <= 0) throw std::invalid_argument("decide() needs max_rollouts or a time budget");
  const auto budget = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(p.time_budget_s));
  const auto search_end = t0 + std::chrono::duration_cast<Clock::duration>(budget * (1 - p.reach_share));
  const auto end = t0 + budget;
  Decision out;
  const reposing::ObjectPoints points = reposing::object_points(object.surface, object.pose);
  auto goal_at = [&](const Eigen::Isometry3d& predicted) {
    return p.goal_anywhere ? reposing::goal_at(goal, predicted) : goal;
  };
  out.goal_flow_now = reposing::goal_flow(points, object.pose, goal_at(object.pose));
  // Its lowest corner is still on the floor it started on.
  auto on_floor = [&](const Eigen::Isometry3d& T) {
    double low = T.translation().z();
    for (int i = 0; i < 3; ++i) low -= std::abs(T.linear()(2, i)) * object.size(i) / 2;
    return std::abs(low - object.floor_z) < 0.015;
  };
  const Surface surface = make_surface(object, p.surface_points);
  auto finish = [&](Decision& d) -> Decision {
    d.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    return d;
  };
  if (surface.point.empty()) {
    out.why_not = "the object has no surface points with normals to push on";
    return finish(out);
  }

  const int threads = std::max(1, p.threads > 0 ? p.threads : static_cast<int>(std::thread::hardware_concurrency()));
  std::vector<std::unique_ptr<InternalModel::Data>> data;
  for (int t = 0; t < threads; ++t) {
    data.push_back(std::make_unique<InternalModel::Data>(model));
    data.back()->start(object.pose, 0.2);  // let the fitted box settle on the model's floor
    data.back()->save();
  }

  // Rolls `batch` out on all threads until done or the search time is up; every
  // thread finishes at least one rollout so a tiny budget still decides something.
  // Each candidate's result goes to its own slot, so which thread rolled it out does
  // not matter: the batch reads back in its own order.
  std::atomic<int> rollouts{0};
  auto out_of_rollouts = [&] { return p.max_rollouts > 0 && rollouts.load() >= p.max_rollouts; };
  auto evaluate = [&](std::vector<Candidate>& batch) {
    std::atomic<std::size_t> next{0};
    auto work = [&](InternalModel::Data& d) {
      bool first = true;
      for (std::size_t i; (i = next++) < batch.size();) {
        if (!first && clocked && Clock::now() > search_end) break;
        first = false;
        d.restore();
        for (std::size_t k = 0; k < batch[i].actions.size(); ++k)
          d.push(to_world(surface, batch[i].actions[k], k == 0 ? object.pose : d.box_pose()), p.rollout);
        Candidate& c = batch[i];
        c.rest = d.box_pose();
        c.flow = reposing::goal_flow(points, c.rest, goal_at(c.rest));
        c.on_floor = on_floor(c.rest);
        c.cost = c.flow + (c.on_floor ? 0.0 : kOffTheFloor);
        ++rollouts;
      }
    };
    std::vector<std::thread> pool;
    for (int t = 1; t < threads; ++t) pool.emplace_back(work, std::ref(*data[t]));
    work(*data[0]);
    for (auto& th : pool) th.join();
  };

  Sampler sampler(surface, object.pose, p);
  const int horizon = std::max(1, p.horizon);
  std::vector<Candidate> evaluated, elites;
  for (int iter = 0; iter == 0 || ((!clocked || Clock::now() < search_end) && !out_of_rollouts()); ++iter) {
    const double shrink = std::pow(0.6, iter);
    // The last batch is cut to the rollouts left, so a decision makes exactly max_rollouts.
    int size = std::max(1, p.samples);
    if (p.max_rollouts > 0) size = std::max(1, std::min(size, p.max_rollouts - rollouts.load()));
    std::vector<Candidate> batch(static_cast<std::size_t>(size));
    for (std::size_t b = 0; b < batch.size(); ++b) {
      // A quarter stays fresh so the search keeps looking elsewhere.
      const bool fresh = elites.empty() || b % 4 == 3;
      const Candidate* e = fresh ? nullptr : &elites[b % elites.size()];
      for (int k = 0; k < horizon; ++k) {
        auto draw = [&] {
          return sampler.above_floor(fresh ? sampler.fresh()
                                           : sampler.near(e->actions[k], std::max(0.005, 0.04 * shrink),
                                                          std::max(0.01, 0.04 * shrink)));
        };
        LocalAction a = draw();
        // Later pushes of a sequence start from a pose only the rollout knows.
        for (int tries = 0; k == 0 && clear && tries < 20 && !clear(to_world(surface, a, object.pose)); ++tries) {
          ++out.clear_rejected;
          a = draw();
        }
        batch[b].actions.push_back(a);
      }
    }
    evaluate(batch);
    for (auto& c : batch) {
      if (c.cost == kInf) continue;
      if (graspable && c.on_floor && graspable(c.rest)) {
        c.graspable = true;
        c.cost -= p.graspable_bonus_m;
        ++out.graspable_ends;
      }
      if (p.keep_tried && horizon == 1)
        out.tried.push_back({to_world(surface, c.actions.front(), object.pose), c.rest, c.graspable});
      evaluated.push_back(std::move(c));
    }
    std::stable_sort(evaluated.begin(), evaluated.end(),
                     [](const Candidate& a, const Candidate& b) { return a.cost < b.cost; });
    elites.assign(evaluated.begin(), evaluated.begin() + std::min<std::size_t>(evaluated.size(), std::max(1, p.elites)));
    out.iterations = iter + 1;
  }
  out.rollouts = rollouts.load();

  // The best candidates in turn, until one the arm can carry out. The search leaves
  // many near-copies of its best at the top: one like a push found unreachable (contact
  // within 2 cm, motion within 3 cm) is not checked again, so the checks go further down.
  std::string last_why;
  std::vector<PushAction> unreachable;
  auto like_unreachable = [&](const PushAction& a) {
    return std::any_of(unreachable.begin(), unreachable.end(), [&](const PushAction& u) {
      return (u.contact - a.contact).norm() < 0.02 && (u.motion - a.motion).norm() < 0.03;
    });
  };
  for (std::size_t i = 0, checks = 0; i < evaluated.size() && static_cast<int>(checks) < p.max_reach_checks; ++i) {
    if (checks > 0 && clocked && Clock::now() > end) break;
    const PushAction a = to_world(surface, evaluated[i].actions.front(), object.pose);
    if (like_unreachable(a)) continue;
    ++checks;
    const std::string why = reachable ? reachable(a) : std::string();
    if (why.empty()) {
      out.found = true;
      out.action = a;
      out.predicted_goal_flow = evaluated[i].flow;
      out.predicted_graspable = evaluated[i].graspable;
      return finish(out);
    }
    ++out.reach_rejected;
    unreachable.push_back(a);
    last_why = why;
  }
  out.why_not = evaluated.empty() ? "no rollout finished in the time budget"
                                  : "none of the best candidates is reachable: " + last_why;
  return finish(out);
}

}  // namespace exg::reposer_mpc
