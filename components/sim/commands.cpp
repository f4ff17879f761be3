#include "components/sim/commands.hpp"

#include <chrono>
#include <cmath>
#include <sstream>
#include <thread>

namespace exg::sim {

namespace {

using Clock = std::chrono::steady_clock;

// Steps the world once, with pacing, observation and the force limit. Returns an
// abort reason, or "" to go on.
class Stepper {
 public:
  Stepper(World& w, const ExecOptions& o) : w_(w), o_(o), t0_(w.time()), wall0_(Clock::now()) {}

  std::string step() {
    w_.step();
    const double f = w_.robot_contact_force();
    max_force_ = std::max(max_force_, f);
    if (o_.observer && w_.time() >= next_observe_) {
      o_.observer();
      next_observe_ = w_.time() + o_.observe_period_s;
    }
    if (o_.real_time) std::this_thread::sleep_until(wall0_ + std::chrono::duration<double>(w_.time() - t0_));
    if (o_.max_contact_force_N > 0 && f > o_.max_contact_force_N) {
      std::ostringstream s;
      s.precision(3);
      s << "force_limit: robot contact force " << f << " N exceeds " << o_.max_contact_force_N << " N";
      return s.str();
    }
    return "";
  }

  ExecResult finish(std::string reason) const {
    return ExecResult{reason.empty(), std::move(reason), w_.time() - t0_, max_force_};
  }
  double elapsed() const { return w_.time() - t0_; }

 private:
  World& w_;
  const ExecOptions& o_;
  double t0_;
  Clock::time_point wall0_;
  double max_force_ = 0;
  double next_observe_ = 0;
};

bool finite(const JointVector& v) {
  for (double x : v)
    if (!std::isfinite(x)) return false;
  return true;
}

// Position and velocity of the trajectory at time t.
void sample(const std::vector<TrajectoryPoint>& pts, double t, JointVector& q, JointVector& qd) {
  if (t <= pts.front().time_from_start) {
    q = pts.front().positions;
    qd = {};
    return;
  }
  if (t >= pts.back().time_from_start) {
    q = pts.back().positions;
    qd = {};
    return;
  }
  std::size_t k = 1;
  while (pts[k].time_from_start < t) ++k;
  const auto& a = pts[k - 1];
  const auto& b = pts[k];
  const double h = b.time_from_start - a.time_from_start, s = (t - a.time_from_start) / h;
  for (int i = 0; i < kArmDof; ++i) {
    if (a.has_velocities && b.has_velocities) {
      // Cubic Hermite.
      const double h00 = 2 * s * s * s - 3 * s * s + 1, h10 = s * s * s - 2 * s * s + s;
      const double h01 = -2 * s * s * s + 3 * s * s, h11 = s * s * s - s * s;
      q[i] = h00 * a.positions[i] + h10 * h * a.velocities[i] + h01 * b.positions[i] + h11 * h * b.velocities[i];
      const double d00 = 6 * s * s - 6 * s, d10 = 3 * s * s - 4 * s + 1, d01 = -6 * s * s + 6 * s, d11 = 3 * s * s - 2 * s;
      qd[i] = (d00 * a.positions[i] + d01 * b.positions[i]) / h + d10 * a.velocities[i] + d11 * b.velocities[i];
    } else {
      q[i] = a.positions[i] + s * (b.positions[i] - a.positions[i]);
      qd[i] = (b.positions[i] - a.positions[i]) / h;
    }
  }
}

}  // namespace

std::string validate_trajectory(const World& world, const std::vector<TrajectoryPoint>& points) {
  if (points.empty()) return "trajectory has no points";
  const auto lo = world.lower_limits(), hi = world.upper_limits();
  double last_t = -1;
  for (std::size_t k = 0; k < points.size(); ++k) {
    const auto& p = points[k];
    const std::string at = "point " + std::to_string(k) + ": ";
    if (!std::isfinite(p.time_from_start) || !finite(p.positions) || (p.has_velocities && !finite(p.velocities)))
      return at + "NaN or Inf in the trajectory";
    if (p.time_from_start <= last_t) return at + "time_from_start must increase";
    last_t = p.time_from_start;
    for (int i = 0; i < kArmDof; ++i) {
      if (p.positions[i] < lo[i] - 1e-9 || p.positions[i] > hi[i] + 1e-9) {
        std::ostringstream s;
        s << at << "joint" << i + 1 << " = " << p.positions[i] << " rad is outside its limits [" << lo[i] << ", "
          << hi[i] << "]";
        return s.str();
      }
    }
  }
  if (points.front().time_from_start == 0) {
    const auto q = world.robot_state().q;
    for (int i = 0; i < kArmDof; ++i)
      // Looser than the 0.08 rad to which segments that press on the object are held, so
      // the segment after a push starts from wherever the push left the arm.
      if (std::abs(points.front().positions[i] - q[i]) > 0.1)
        return "point 0 at t = 0 is " + std::to_string(std::abs(points.front().positions[i] - q[i])) +
               " rad away from joint" + std::to_string(i + 1) + "'s current position";
  }
  return "";
}

ExecResult run_trajectory(World& world, const std::vector<TrajectoryPoint>& given, const ExecOptions& options) {
  if (auto why = validate_trajectory(world, given); !why.empty()) return ExecResult{false, "invalid: " + why, 0, 0};
  // A trajectory that does not start at t = 0 starts from where the arm is.
  std::vector<TrajectoryPoint> pts = given;
  if (pts.front().time_from_start > 0) {
    TrajectoryPoint start;
    start.positions = world.robot_state().q;
    start.has_velocities = pts.front().has_velocities;
    pts.insert(pts.begin(), start);
  }
  Stepper stepper(world, options);
  const double end = pts.back().time_from_start;
  JointVector q, qd;
  while (true) {
    sample(pts, stepper.elapsed(), q, qd);
    world.hold_joints(q, qd);
    if (auto why = stepper.step(); !why.empty()) {
      world.hold_joints(world.robot_state().q);
      return stepper.finish(why);
    }
    if (stepper.elapsed() < end) continue;
    const auto now = world.robot_state();
    double worst = 0;
    for (int i = 0; i < kArmDof; ++i) worst = std::max(worst, std::abs(now.q[i] - pts.back().positions[i]));
    if (worst <= options.goal_tolerance_rad) return stepper.finish("");
    if (stepper.elapsed() > end + options.settle_s) {
      std::ostringstream s;
      s << "goal_tolerance: a joint is " << worst << " rad from the goal after " << options.settle_s << " s";
      return stepper.finish(s.str());
    }
  }
}

ExecResult run_push(World& world, const double direction[3], double distance_m, double speed_mps,
                    const ExecOptions& options) {
  const double n = std::sqrt(direction[0] * direction[0] + direction[1] * direction[1] + direction[2] * direction[2]);
  if (!std::isfinite(n) || n < 1e-9) return ExecResult{false, "invalid: push direction is zero, NaN or Inf", 0, 0};
  if (!std::isfinite(distance_m) || distance_m <= 0 || distance_m > 0.5)
    return ExecResult{false, "invalid: push distance must be in (0, 0.5] m", 0, 0};
  if (!std::isfinite(speed_mps) || speed_mps <= 0 || speed_mps > 0.5)
    return ExecResult{false, "invalid: push speed must be in (0, 0.5] m/s", 0, 0};
  const double dir[3] = {direction[0] / n, direction[1] / n, direction[2] / n};
  const auto start = world.robot_state();
  Stepper stepper(world, options);
  const double duration = distance_m / speed_mps;
  std::string reason;
  while (true) {
    const double s = std::min(stepper.elapsed(), duration) * speed_mps;
    double x[3];
    for (int r = 0; r < 3; ++r) x[r] = start.ee_position[r] + s * dir[r];
    world.hold_tcp(x, start.ee_quaternion);
    if (reason = stepper.step(); !reason.empty()) break;
    const auto now = world.robot_state();
    double lag = 0;
    for (int r = 0; r < 3; ++r) lag += (x[r] - now.ee_position[r]) * (x[r] - now.ee_position[r]);
    if (std::sqrt(lag) > 0.04) {
      reason = "blocked: the hand is more than 4 cm behind the pushed path";
      break;
    }
    if (stepper.elapsed() >= duration + 0.2) break;
  }
  world.hold_joints(world.robot_state().q);
  return stepper.finish(reason);
}

ExecResult run_gripper(World& world, double width_m, double force_N, const ExecOptions& options) {
  if (!std::isfinite(width_m) || width_m < 0 || width_m > world.gripper().stroke_m + 1e-9)
    return ExecResult{false, "invalid: gripper width must be in [0, " + std::to_string(world.gripper().stroke_m) + "] m",
                      0, 0};
  if (!std::isfinite(force_N) || force_N <= 0)
    return ExecResult{false, "invalid: gripper force must be positive", 0, 0};
  world.set_gripper(width_m, force_N);
  Stepper stepper(world, options);
  double still_since = -1;
  while (stepper.elapsed() < 2.0) {
    if (auto why = stepper.step(); !why.empty()) return stepper.finish(why);
    if (world.finger_speed() < 1e-3) {
      if (still_since < 0) still_since = stepper.elapsed();
      if (stepper.elapsed() - still_since > 0.1) break;
    } else {
      still_since = -1;
    }
  }
  return stepper.finish("");
}

}  // namespace exg::sim
