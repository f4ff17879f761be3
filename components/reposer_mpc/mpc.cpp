#include "components/reposer_mpc/mpc.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <random>
#include <stdexcept>
#include <thread>

#include "components/reposing/in_bin.hpp"
#include "planners/primitives.hpp"

namespace exg::reposer_mpc {

namespace {

using Clock = std::chrono::steady_clock;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kOffTheFloor = 1.0;  // m of goal flow: worse than any pose in the bin (out of it, or held up)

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
  double first_flow = kInf;  // after its first push (the one made), where it has more
  Eigen::Isometry3d first_rest = Eigen::Isometry3d::Identity();  // and where the box rests then
  bool on_floor = false;
  bool graspable = false;
  bool blocked = false;  // the hand gave up on one of its pushes
  Eigen::Isometry3d rest = Eigen::Isometry3d::Identity();
  double nominal_cost = kInf;  // in the first model, when `cost` is the ensemble's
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

// The contacts of given pushes, in the frame of the box at X_WB.
Surface surface_of(const std::vector<PushAction>& pushes, const Eigen::Isometry3d& X_WB) {
  Surface s;
  const Eigen::Isometry3d X_BW = X_WB.inverse();
  for (const PushAction& a : pushes) {
    s.point.push_back(X_BW * a.contact);
    s.normal.push_back(X_BW.linear() * a.normal.normalized());
  }
  return s;
}

// What decide_impl does with the pushes it is given.
enum class Given {
  kNone,   // decide(): none, the search alone
  kOnly,   // decide_among(): those pushes instead of the search's
  kFirst,  // decide_from(): those pushes as the search's first batch
};

// decide(), decide_among() and decide_from().
Decision decide_impl(const std::vector<const InternalModel*>& models, const ObjectView& object,
                     const Eigen::Isometry3d& goal, const ReachCheck& reachable, const MpcParams& p,
                     const ClearCheck& clear, const GraspCheck& graspable, const std::vector<PushAction>& given,
                     Given use);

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
    a.motion = planners::motion_above_floor(pose_ * s_.point[a.point], a.motion);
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

// How decide() prices a candidate: where its rollout leaves the box, against the goal.
class Scorer {
 public:
  Scorer(const ObjectView& object, const Eigen::Isometry3d& goal, const MpcParams& p, const GraspCheck& graspable)
      : object_(object), goal_(goal), p_(p), graspable_(graspable),
        points_(reposing::object_points(object.surface, object.pose)) {}

  double flow_now() const { return flow_at(object_.pose); }
  double flow_at(const Eigen::Isometry3d& pose) const { return reposing::goal_flow(points_, pose, goal_at(pose)); }

  // Rolls `c` out in `d` from the state it saved and prices the end, all but the
  // graspable bonus. Safe on any thread: it writes only `d` and `c`.
  void roll(InternalModel::Data& d, const Surface& surface, Candidate& c) const {
    d.restore();
    c.blocked = false;
    for (std::size_t k = 0; k < c.actions.size(); ++k) {
      c.blocked |= d.push(to_world(surface, c.actions[k], k == 0 ? object_.pose : d.box_pose()), p_.rollout);
      if (k == 0 && c.actions.size() > 1) {
        c.first_rest = d.box_pose();
        c.first_flow = flow_at(c.first_rest);
      }
    }
    c.rest = d.box_pose();
    c.flow = flow_at(c.rest);
    if (c.actions.size() == 1) c.first_flow = c.flow;
    c.on_floor = on_floor(c.rest);
    c.cost = c.flow + (c.on_floor ? 0.0 : kOffTheFloor) + (c.blocked ? p_.blocked_penalty_m : 0.0);
    c.graspable = false;
  }

  // The bonus of an end where a grasp fits. On any thread: the GraspCheck is safe on several.
  void credit_graspable(Candidate& c) const {
    if (c.cost == kInf || !graspable_ || !c.on_floor || !graspable_(c.rest)) return;
    c.graspable = true;
    c.cost -= p_.graspable_bonus_m;
  }

 private:
  Eigen::Isometry3d goal_at(const Eigen::Isometry3d& predicted) const {
    return p_.goal_anywhere ? reposing::goal_at(goal_, predicted) : goal_;
  }
  // Still on the floor it started on, in the bin.
  bool on_floor(const Eigen::Isometry3d& T) const {
    return reposing::rests_in_bin(T, object_.size, object_.bin, object_.floor_z);
  }

  const ObjectView& object_;
  const Eigen::Isometry3d goal_;
  const MpcParams& p_;
  const GraspCheck& graspable_;
  const reposing::ObjectPoints points_;
};

void require_models(const std::vector<const InternalModel*>& models) {
  if (models.empty() || std::find(models.begin(), models.end(), nullptr) != models.end())
    throw std::invalid_argument("the reposer needs at least one model and no null ones");
}

}  // namespace

bool alike(const PushAction& a, const PushAction& b) {
  return (a.contact - b.contact).norm() < 0.02 && (a.motion - b.motion).norm() < 0.03;
}

double robust_cost(std::vector<double> costs, double quantile) {
  if (costs.empty()) throw std::invalid_argument("robust_cost() needs at least one cost");
  if (!(quantile >= 0 && quantile <= 1)) throw std::invalid_argument("robust_cost(): the quantile must be in [0, 1]");
  std::sort(costs.begin(), costs.end());
  const auto i = static_cast<std::size_t>(std::ceil(quantile * static_cast<double>(costs.size() - 1)));
  return costs[i];
}

PushScore score_push(const std::vector<const InternalModel*>& models, const ObjectView& object,
                     const Eigen::Isometry3d& goal, const PushAction& push, const MpcParams& p,
                     const GraspCheck& graspable) {
  require_models(models);
  const Scorer scorer(object, goal, p, graspable);
  const Eigen::Isometry3d X_BW = object.pose.inverse();
  const Surface one{{X_BW * push.contact}, {X_BW.linear() * push.normal.normalized()}};
  PushScore out;
  for (const InternalModel* m : models) {
    InternalModel::Data d(*m);
    d.start(object.pose, 0.2);  // as decide() starts its rollouts
    d.save();
    Candidate c;
    c.actions.push_back({0, push.motion});
    scorer.roll(d, one, c);
    scorer.credit_graspable(c);
    out.costs.push_back(c.cost);
  }
  out.robust = robust_cost(out.costs, p.robust_quantile);
  return out;
}

Decision decide(const InternalModel& model, const ObjectView& object, const Eigen::Isometry3d& goal,
                const ReachCheck& reachable, const MpcParams& p, const ClearCheck& clear,
                const GraspCheck& graspable) {
  return decide(std::vector<const InternalModel*>{&model}, object, goal, reachable, p, clear, graspable);
}

Decision decide(const std::vector<const InternalModel*>& models, const ObjectView& object,
                const Eigen::Isometry3d& goal, const ReachCheck& reachable, const MpcParams& p,
                const ClearCheck& clear, const GraspCheck& graspable) {
  return decide_impl(models, object, goal, reachable, p, clear, graspable, {}, Given::kNone);
}

Decision decide_among(const std::vector<const InternalModel*>& models, const ObjectView& object,
                      const Eigen::Isometry3d& goal, const std::vector<PushAction>& pushes,
                      const ReachCheck& reachable, const MpcParams& params, const ClearCheck& clear,
                      const GraspCheck& graspable) {
  return decide_impl(models, object, goal, reachable, params, clear, graspable, pushes, Given::kOnly);
}

Decision decide_from(const std::vector<const InternalModel*>& models, const ObjectView& object,
                     const Eigen::Isometry3d& goal, const std::vector<PushAction>& pushes,
                     const ReachCheck& reachable, const MpcParams& params, const ClearCheck& clear,
                     const GraspCheck& graspable) {
  return decide_impl(models, object, goal, reachable, params, clear, graspable, pushes, Given::kFirst);
}

namespace {

Decision decide_impl(const std::vector<const InternalModel*>& models, const ObjectView& object,
                     const Eigen::Isometry3d& goal, const ReachCheck& reachable, const MpcParams& p,
                     const ClearCheck& clear, const GraspCheck& graspable, const std::vector<PushAction>& given,
                     Given use) {
  require_models(models);
  const bool only_given = use == Given::kOnly;
  const auto t0 = Clock::now();
  // Without a time budget the search is bounded by counts alone (rollouts, reach
  // checks), so a decision is a function of its inputs and seed, whatever the load.
  const bool clocked = p.time_budget_s > 0;
  if (!only_given && !clocked && p.max_rollouts <= 0)
    throw std::invalid_argument("decide() needs max_rollouts or a time budget");
  const auto budget = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(p.time_budget_s));
  const auto search_end = t0 + std::chrono::duration_cast<Clock::duration>(budget * (1 - p.reach_share));
  const auto end = t0 + budget;
  Decision out;
  const Scorer scorer(object, goal, p, graspable);
  out.goal_flow_now = scorer.flow_now();
  // Given pushes are their own contacts, after the completed surface's when the search
  // goes on from them.
  Surface surface = only_given ? Surface{} : make_surface(object, p.surface_points);
  const int first_given = static_cast<int>(surface.point.size());
  if (use != Given::kNone) {
    const Surface g = surface_of(given, object.pose);
    surface.point.insert(surface.point.end(), g.point.begin(), g.point.end());
    surface.normal.insert(surface.normal.end(), g.normal.begin(), g.normal.end());
  }
  auto finish = [&](Decision& d) -> Decision {
    d.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    return d;
  };
  if (surface.point.empty()) {
    out.why_not = only_given ? "no pushes given" : "the object has no surface points with normals to push on";
    return finish(out);
  }

  const int threads = std::max(1, p.threads > 0 ? p.threads : static_cast<int>(std::thread::hardware_concurrency()));
  // data[m][t]: thread t's state in model m; the other models only where they re-score.
  const std::size_t in_use = p.robust_candidates > 0 ? models.size() : 1;
  // Runs `work(t)` for every thread t, t = 0 on this one.
  auto on_threads = [threads](const std::function<void(int)>& work) {
    std::vector<std::thread> pool;
    for (int t = 1; t < threads; ++t) pool.emplace_back(work, t);
    work(0);
    for (auto& th : pool) th.join();
  };
  std::vector<std::vector<std::unique_ptr<InternalModel::Data>>> data(in_use);
  for (auto& each : data) each.resize(static_cast<std::size_t>(threads));
  // Each thread makes its own, at once (making and settling them is a tenth of a
  // decision); each model's box settles on one thread, and the others start from there.
  const auto settles_on = [threads](std::size_t m) { return static_cast<int>(m % static_cast<std::size_t>(threads)); };
  on_threads([&](int t) {
    for (std::size_t m = 0; m < in_use; ++m) {
      auto& d = data[m][static_cast<std::size_t>(t)];
      d = std::make_unique<InternalModel::Data>(*models[m]);
      if (settles_on(m) != t) continue;
      d->start(object.pose, 0.2);  // let the fitted box settle on the model's floor
      d->save();
    }
  });
  for (std::size_t m = 0; m < in_use; ++m)
    for (int t = 0; t < threads; ++t)
      if (settles_on(m) != t) data[m][static_cast<std::size_t>(t)]->start_as(*data[m][static_cast<std::size_t>(settles_on(m))]);

  // Rolls each candidate out in its model on all threads until done or (clocked)
  // `until`, and asks whether a grasp fits where it ends. Past `until` only the batch's
  // first rollout still starts, so a tiny budget still decides something, but a thread
  // the scheduler starts late does not begin another one after the deadline. Each
  // candidate's result goes to its own slot, so which thread rolled it out does not
  // matter: the batch reads back in its own order.
  struct Rollout {
    Candidate* candidate;
    std::size_t model;
  };
  std::atomic<int> rollouts{0}, blocked{0};
  auto out_of_rollouts = [&] { return only_given || (p.max_rollouts > 0 && rollouts.load() >= p.max_rollouts); };
  auto evaluate = [&](const std::vector<Rollout>& batch, Clock::time_point until) {
    std::atomic<std::size_t> next{0};
    on_threads([&](int t) {
      for (std::size_t i; (i = next++) < batch.size();) {
        if (i > 0 && clocked && Clock::now() > until) break;
        Candidate& c = *batch[i].candidate;
        scorer.roll(*data[batch[i].model][static_cast<std::size_t>(t)], surface, c);
        scorer.credit_graspable(c);
        ++rollouts;
        if (c.blocked) ++blocked;
      }
    });
  };
  auto in_model = [](std::vector<Candidate>& candidates, std::size_t m) {
    std::vector<Rollout> batch;
    for (Candidate& c : candidates) batch.push_back({&c, m});
    return batch;
  };
  Sampler sampler(surface, object.pose, p);
  const int horizon = std::max(1, p.horizon);
  std::vector<Candidate> evaluated, elites;
  for (int iter = 0; iter == 0 || ((!clocked || Clock::now() < search_end) && !out_of_rollouts()); ++iter) {
    const double shrink = std::pow(0.6, iter);
    std::vector<Candidate> batch;
    if (use != Given::kNone && iter == 0) {  // every given push the hand can start, in order
      for (std::size_t i = 0; i < given.size(); ++i) {
        if (use == Given::kOnly && clear && !clear(given[i])) {  // decide_from's are checked already
          ++out.clear_rejected;
          continue;
        }
        batch.emplace_back().actions.push_back({first_given + static_cast<int>(i), given[i].motion});
      }
      if (p.max_rollouts > 0 && use == Given::kFirst && static_cast<int>(batch.size()) > p.max_rollouts)
        batch.resize(static_cast<std::size_t>(p.max_rollouts));
    } else {
      // The last batch is cut to the rollouts left, so a decision makes exactly max_rollouts.
      int size = std::max(1, p.samples);
      if (p.max_rollouts > 0) size = std::max(1, std::min(size, p.max_rollouts - rollouts.load()));
      batch.resize(static_cast<std::size_t>(size));
      for (std::size_t b = 0; b < batch.size(); ++b) {
        // A quarter stays fresh so the search keeps looking elsewhere.
        const bool fresh = elites.empty() || b % 4 == 3;
        const Candidate* e = fresh ? nullptr : &elites[b % elites.size()];
        for (int k = 0; k < horizon; ++k) {
          // An elite from a given push has one push; a longer sequence goes on fresh.
          const bool fresh_k = fresh || static_cast<std::size_t>(k) >= e->actions.size();
          auto draw = [&] {
            return sampler.above_floor(fresh_k ? sampler.fresh()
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
    }
    evaluate(in_model(batch, 0), search_end);
    for (auto& c : batch) {
      if (c.cost == kInf) continue;
      if (c.graspable) ++out.graspable_ends;
      if (p.keep_tried && horizon == 1)
        out.tried.push_back({to_world(surface, c.actions.front(), object.pose), c.rest, c.graspable, c.blocked});
      evaluated.push_back(std::move(c));
    }
    std::stable_sort(evaluated.begin(), evaluated.end(),
                     [](const Candidate& a, const Candidate& b) { return a.cost < b.cost; });
    elites.assign(evaluated.begin(), evaluated.begin() + std::min<std::size_t>(evaluated.size(), std::max(1, p.elites)));
    out.iterations = iter + 1;
  }
  for (auto& c : evaluated) c.nominal_cost = c.cost;

  // The best few again in every other model, ranked by their robust cost ahead of the
  // rest (which keep the nominal order), and checked for the arm's reach in that order.
  // Bounded by counts like the search: the same inputs, the same ranking. A candidate is
  // re-scored only once it could come next: with the worst case (quantile 1) its robust
  // cost is at least its nominal one, so one whose nominal cost is already above a
  // re-scored candidate's robust cost cannot come before it, and is re-scored only if
  // every candidate before it turns out unreachable. The order, and so the decision, is
  // the one re-scoring them all would give.
  const std::size_t robust = models.size() > 1 ? std::min<std::size_t>(evaluated.size(), std::max(0, p.robust_candidates)) : 0;
  const bool worst_case = p.robust_quantile >= 1;
  std::vector<char> rescored(robust, 0), done(evaluated.size(), 0);
  // Re-scores the first `count` of `robust` not yet re-scored, every other model of
  // each in one batch.
  auto rescore = [&](std::size_t count) {
    std::vector<std::size_t> which;
    for (std::size_t i = 0; i < robust && which.size() < count; ++i)
      if (!rescored[i]) which.push_back(i);
    // again[k][m - 1]: candidate which[k] in model m.
    std::vector<std::vector<Candidate>> again(which.size());
    std::vector<Rollout> batch;
    for (std::size_t k = 0; k < which.size(); ++k) {
      again[k].assign(models.size() - 1, evaluated[which[k]]);
      for (std::size_t m = 1; m < models.size(); ++m) {
        again[k][m - 1].cost = kInf;
        batch.push_back({&again[k][m - 1], m});
      }
    }
    const int before = rollouts.load();
    evaluate(batch, end);
    out.robust_rollouts += rollouts.load() - before;
    for (std::size_t k = 0; k < which.size(); ++k) {
      Candidate& c = evaluated[which[k]];
      std::vector<double> costs{c.cost};
      for (const Candidate& in_m : again[k]) {
        if (in_m.cost == kInf) continue;  // out of time (a clocked decision)
        costs.push_back(in_m.cost);
        c.blocked |= in_m.blocked;
      }
      c.cost = robust_cost(costs, p.robust_quantile);
      rescored[which[k]] = 1;
    }
  };
  // With the worst case one at a time, so that the rollouts a decision reports do not
  // depend on the number of threads either; otherwise all at once, as each is needed.
  const std::size_t at_once = worst_case ? 1 : robust;
  // The next candidate in the order of the robust ranking, or none left.
  auto next = [&]() -> std::optional<std::size_t> {
    for (;;) {
      // The re-scored one first in the ranking, and the first not yet re-scored, whose
      // nominal cost bounds its robust one from below (ties keep the nominal order).
      std::optional<std::size_t> known, unknown;
      for (std::size_t i = 0; i < robust; ++i) {
        if (done[i]) continue;
        if (!rescored[i]) {
          if (!unknown) unknown = i;
        } else if (!known || evaluated[i].cost < evaluated[*known].cost) {
          known = i;
        }
      }
      const bool could_come_first =
          unknown && (!known || !worst_case || evaluated[*unknown].nominal_cost < evaluated[*known].cost ||
                      (evaluated[*unknown].nominal_cost == evaluated[*known].cost && *unknown < *known));
      if (could_come_first && clocked && Clock::now() > end) {
        // Out of time: the rest keep their nominal cost, as those whose re-scoring no
        // model finished do.
        std::fill(rescored.begin(), rescored.end(), 1);
        continue;
      }
      if (could_come_first) {
        rescore(at_once);
        continue;
      }
      if (known) return known;
      for (std::size_t i = robust; i < evaluated.size(); ++i)
        if (!done[i]) return i;
      return std::nullopt;
    }
  };

  // The best candidates in turn, until one the arm can carry out. The search leaves
  // many near-copies of its best at the top: one like a push found unreachable (contact
  // within 2 cm, motion within 3 cm) is not checked again, so the checks go further down.
  std::string last_why;
  std::vector<PushAction> unreachable;
  auto like_unreachable = [&](const PushAction& a) {
    return std::any_of(unreachable.begin(), unreachable.end(), [&](const PushAction& u) { return alike(u, a); });
  };
  auto finish_counts = [&] {
    out.rollouts = rollouts.load();
    out.blocked_rollouts = blocked.load();
  };
  for (int checks = 0; checks < p.max_reach_checks;) {
    if (checks > 0 && clocked && Clock::now() > end) break;
    const std::optional<std::size_t> at = next();
    if (!at) break;
    const std::size_t i = *at;
    done[i] = 1;
    const PushAction a = to_world(surface, evaluated[i].actions.front(), object.pose);
    if (like_unreachable(a)) continue;
    ++checks;
    const std::string why = reachable ? reachable(a) : std::string();
    if (why.empty()) {
      out.found = true;
      out.action = a;
      out.predicted_goal_flow = evaluated[i].flow;
      out.predicted_first_goal_flow = evaluated[i].first_flow;
      if (evaluated[i].actions.size() > 1) {
        out.then = to_world(surface, evaluated[i].actions[1], evaluated[i].first_rest);
        out.then_from = evaluated[i].first_rest;
      }
      out.predicted_graspable = evaluated[i].graspable;
      out.predicted_blocked = evaluated[i].blocked;
      out.predicted_cost = evaluated[i].cost;
      out.nominal_cost = evaluated[i].nominal_cost;
      finish_counts();
      return finish(out);
    }
    ++out.reach_rejected;
    unreachable.push_back(a);
    last_why = why;
  }
  finish_counts();
  out.why_not = evaluated.empty() ? (only_given ? "no given push the hand can start" : "no rollout finished in the time budget")
                                  : "none of the best candidates is reachable: " + last_why;
  return finish(out);
}

}  // namespace

}  // namespace exg::reposer_mpc
