#include "components/sim/world.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Dense>

namespace exg::sim {

namespace {

int require_id(const mjModel* m, mjtObj type, const char* name) {
  const int id = mj_name2id(m, type, name);
  if (id < 0) throw std::runtime_error(std::string("scene has no ") + mju_type2Str(type) + " named '" + name + "'");
  return id;
}

// Joint PD gains (per joint, N·m/rad and N·m·s/rad), as Franka's own examples use.
constexpr std::array<double, kArmDof> kKp{600, 600, 600, 600, 250, 150, 50};
constexpr std::array<double, kArmDof> kKd{50, 50, 50, 50, 30, 25, 15};
// Cartesian impedance of the TCP for pushes.
constexpr double kKpPos = 1500, kKdPos = 90, kKpRot = 60, kKdRot = 6, kKdNull = 5;
// Finger position loop; its output is limited to the grip force.
// Stable with explicit integration: kd * dt / m_finger well below 2.
constexpr double kKpFinger = 2000, kKdFinger = 8;

}  // namespace

World::World(const std::string& scene_xml, const planners::GripperFacts& gripper) : gripper_(gripper) {
  planners::require_valid(gripper);
  char error[1024] = "";
  m_ = mj_loadXML(scene_xml.c_str(), nullptr, error, sizeof error);
  if (!m_) throw std::runtime_error("cannot load " + scene_xml + ": " + error);
  d_ = mj_makeData(m_);
  for (int i = 0; i < kArmDof; ++i) {
    const std::string name = "joint" + std::to_string(i + 1);
    const int j = require_id(m_, mjOBJ_JOINT, name.c_str());
    qpos_adr_[i] = m_->jnt_qposadr[j];
    dof_adr_[i] = m_->jnt_dofadr[j];
  }
  const char* fingers[] = {"finger_left", "finger_right"};
  const char* pads[] = {"left_pad", "right_pad"};
  for (int i = 0; i < 2; ++i) {
    const int j = require_id(m_, mjOBJ_JOINT, fingers[i]);
    finger_qpos_[i] = m_->jnt_qposadr[j];
    finger_dof_[i] = m_->jnt_dofadr[j];
    m_->jnt_range[2 * j] = 0;
    m_->jnt_range[2 * j + 1] = gripper.stroke_m / 2;
    pad_geom_[i] = require_id(m_, mjOBJ_GEOM, pads[i]);
    m_->geom_friction[3 * pad_geom_[i]] = gripper.pad_friction;
  }
  floor_geom_ = require_id(m_, mjOBJ_GEOM, "bin_floor");

  tcp_site_ = require_id(m_, mjOBJ_SITE, "tcp");
  box_body_ = require_id(m_, mjOBJ_BODY, "box");
  box_geom_ = require_id(m_, mjOBJ_GEOM, "box_geom");
  const int box_joint = require_id(m_, mjOBJ_JOINT, "box_joint");
  box_qpos_ = m_->jnt_qposadr[box_joint];
  box_dof_ = m_->jnt_dofadr[box_joint];
  first_robot_body_ = require_id(m_, mjOBJ_BODY, "link0");
  finger_force_ = gripper.grip_force_N;
  finger_ref_ = gripper.stroke_m / 2;
  q_ref_ = kHomeJoints;
  mj_forward(m_, d_);
}

World::~World() {
  mj_deleteData(d_);
  mj_deleteModel(m_);
}

bool World::is_robot_geom(int geom) const { return m_->body_rootid[m_->geom_bodyid[geom]] == first_robot_body_; }

JointVector World::lower_limits() const {
  JointVector v;
  for (int i = 0; i < kArmDof; ++i) v[i] = m_->jnt_range[2 * m_->dof_jntid[dof_adr_[i]]];
  return v;
}

JointVector World::upper_limits() const {
  JointVector v;
  for (int i = 0; i < kArmDof; ++i) v[i] = m_->jnt_range[2 * m_->dof_jntid[dof_adr_[i]] + 1];
  return v;
}

void World::reset(const EpisodeSpec& e, double settle_s) {
  episode_ = e;
  // The box: size, mass and inertia of a solid cuboid of the episode's density.
  const double hx = e.size[0] / 2, hy = e.size[1] / 2, hz = e.size[2] / 2;
  m_->geom_size[3 * box_geom_] = hx;
  m_->geom_size[3 * box_geom_ + 1] = hy;
  m_->geom_size[3 * box_geom_ + 2] = hz;
  m_->geom_rbound[box_geom_] = std::sqrt(hx * hx + hy * hy + hz * hz);
  const double mass = e.density * e.size[0] * e.size[1] * e.size[2];
  m_->body_mass[box_body_] = mass;
  m_->body_inertia[3 * box_body_] = mass / 12 * (e.size[1] * e.size[1] + e.size[2] * e.size[2]);
  m_->body_inertia[3 * box_body_ + 1] = mass / 12 * (e.size[0] * e.size[0] + e.size[2] * e.size[2]);
  m_->body_inertia[3 * box_body_ + 2] = mass / 12 * (e.size[0] * e.size[0] + e.size[1] * e.size[1]);
  // Table and bin friction; MuJoCo takes the larger of two geoms' frictions, and the
  // box's own is low, so box-on-bin contacts get the episode's value.
  for (int g = 0; g < m_->ngeom; ++g)
    if (!is_robot_geom(g) && g != box_geom_ && m_->geom_bodyid[g] != box_body_) m_->geom_friction[3 * g] = e.friction;

  mj_resetData(m_, d_);
  mj_setConst(m_, d_);
  mj_resetData(m_, d_);
  for (int i = 0; i < kArmDof; ++i) d_->qpos[qpos_adr_[i]] = kHomeJoints[i];
  for (int i = 0; i < 2; ++i) d_->qpos[finger_qpos_[i]] = gripper_.stroke_m / 2;
  double* bq = d_->qpos + box_qpos_;
  bq[0] = e.position[0];
  bq[1] = e.position[1];
  bq[2] = e.position[2];
  bq[3] = std::cos(e.yaw / 2);
  bq[4] = 0;
  bq[5] = 0;
  bq[6] = std::sin(e.yaw / 2);
  mj_forward(m_, d_);
  hold_joints(kHomeJoints);
  set_gripper(gripper_.stroke_m, gripper_.grip_force_N);
  const int steps = static_cast<int>(settle_s / m_->opt.timestep);
  for (int i = 0; i < steps; ++i) step();
}

void World::show(const JointVector& q, double finger_width, const double box_position[3],
                 const double box_quaternion[4]) {
  for (int i = 0; i < kArmDof; ++i) d_->qpos[qpos_adr_[i]] = q[i];
  for (int i = 0; i < 2; ++i) d_->qpos[finger_qpos_[i]] = std::clamp(finger_width / 2, 0.0, gripper_.stroke_m / 2);
  std::copy(box_position, box_position + 3, d_->qpos + box_qpos_);
  std::copy(box_quaternion, box_quaternion + 4, d_->qpos + box_qpos_ + 3);
  mju_zero(d_->qvel, m_->nv);
  mj_forward(m_, d_);
}

void World::hold_joints(const JointVector& q, const JointVector& qd) {
  mode_ = Mode::joints;
  q_ref_ = q;
  qd_ref_ = qd;
}

void World::hold_tcp(const double position[3], const double quaternion[4]) {
  mode_ = Mode::tcp;
  std::copy(position, position + 3, x_ref_);
  std::copy(quaternion, quaternion + 4, quat_ref_);
}

void World::set_gripper(double width_m, double force_N) {
  finger_ref_ = std::clamp(width_m / 2, 0.0, gripper_.stroke_m / 2);
  finger_force_ = std::clamp(force_N, 0.0, gripper_.grip_force_N);
}

void World::apply_control() {
  std::fill(d_->ctrl, d_->ctrl + m_->nu, 0.0);
  std::array<double, kArmDof> tau{};
  if (mode_ == Mode::joints) {
    for (int i = 0; i < kArmDof; ++i)
      tau[i] = kKp[i] * (q_ref_[i] - d_->qpos[qpos_adr_[i]]) + kKd[i] * (qd_ref_[i] - d_->qvel[dof_adr_[i]]);
  } else {
    // Jacobian-transpose impedance on the TCP, with joint damping in the null space.
    std::vector<mjtNum> jacp(3 * m_->nv), jacr(3 * m_->nv);
    mj_jacSite(m_, d_, jacp.data(), jacr.data(), tcp_site_);
    Eigen::Matrix<double, 6, kArmDof> J;
    Eigen::Matrix<double, kArmDof, 1> qd;
    for (int i = 0; i < kArmDof; ++i) {
      for (int r = 0; r < 3; ++r) {
        J(r, i) = jacp[r * m_->nv + dof_adr_[i]];
        J(r + 3, i) = jacr[r * m_->nv + dof_adr_[i]];
      }
      qd(i) = d_->qvel[dof_adr_[i]];
    }
    const double* x = d_->site_xpos + 3 * tcp_site_;
    double quat[4], err_local[3], err_world[3];
    mju_mat2Quat(quat, d_->site_xmat + 9 * tcp_site_);
    mju_subQuat(err_local, quat_ref_, quat);  // rotation from current to reference, in the TCP frame
    mju_mulMatVec(err_world, d_->site_xmat + 9 * tcp_site_, err_local, 3, 3);
    const Eigen::Matrix<double, 6, 1> v = J * qd;
    Eigen::Matrix<double, 6, 1> f;
    for (int r = 0; r < 3; ++r) {
      f(r) = kKpPos * (x_ref_[r] - x[r]) - kKdPos * v(r);
      f(r + 3) = kKpRot * err_world[r] - kKdRot * v(r + 3);
    }
    const Eigen::Matrix<double, kArmDof, 6> Jt = J.transpose();
    const Eigen::Matrix<double, 6, 6> JJt = J * Jt + 1e-4 * Eigen::Matrix<double, 6, 6>::Identity();
    const Eigen::Matrix<double, kArmDof, kArmDof> N =
        Eigen::Matrix<double, kArmDof, kArmDof>::Identity() - Jt * JJt.ldlt().solve(J);
    const Eigen::Matrix<double, kArmDof, 1> t = Jt * f - N * (kKdNull * qd);
    for (int i = 0; i < kArmDof; ++i) tau[i] = t(i);
  }
  for (int i = 0; i < kArmDof; ++i) {
    tau[i] += d_->qfrc_bias[dof_adr_[i]];  // gravity and Coriolis
    d_->ctrl[i] = std::clamp(tau[i], -kTorqueLimits[i], kTorqueLimits[i]);
  }
  for (int i = 0; i < 2; ++i) {
    const double f = kKpFinger * (finger_ref_ - d_->qpos[finger_qpos_[i]]) - kKdFinger * d_->qvel[finger_dof_[i]] +
                     d_->qfrc_bias[finger_dof_[i]];
    d_->ctrl[kArmDof + i] = std::clamp(f, -finger_force_, finger_force_);
  }
}

void World::step() {
  apply_control();
  mj_step(m_, d_);
}

RobotStateData World::robot_state() const {
  RobotStateData s;
  s.time = d_->time;
  for (int i = 0; i < kArmDof; ++i) {
    s.q[i] = d_->qpos[qpos_adr_[i]];
    s.qd[i] = d_->qvel[dof_adr_[i]];
  }
  std::copy(d_->site_xpos + 3 * tcp_site_, d_->site_xpos + 3 * tcp_site_ + 3, s.ee_position);
  mju_mat2Quat(s.ee_quaternion, d_->site_xmat + 9 * tcp_site_);
  s.finger_width = d_->qpos[finger_qpos_[0]] + d_->qpos[finger_qpos_[1]];
  s.gripper_force = (std::abs(d_->ctrl[kArmDof]) + std::abs(d_->ctrl[kArmDof + 1])) / 2;
  for (int i = 0; i < d_->ncon; ++i) {
    const mjContact& c = d_->contact[i];
    const bool robot1 = is_robot_geom(c.geom1), robot2 = is_robot_geom(c.geom2);
    if (robot1 == robot2) continue;  // not the robot's, or the robot on itself
    mjtNum f[6], world_f[3];
    mj_contactForce(m_, d_, i, f);
    // The contact frame's rows are its normal (geom1 -> geom2) and tangents; the force
    // acts on geom2, and its opposite on geom1.
    mju_mulMatTVec(world_f, c.frame, f, 3, 3);
    for (int k = 0; k < 3; ++k) s.wrist_force[k] += robot2 ? world_f[k] : -world_f[k];
  }
  return s;
}

BoxTruth World::box_truth() const {
  BoxTruth b;
  std::copy(d_->xpos + 3 * box_body_, d_->xpos + 3 * box_body_ + 3, b.position);
  std::copy(d_->xquat + 4 * box_body_, d_->xquat + 4 * box_body_ + 4, b.quaternion);
  for (int i = 0; i < 3; ++i) b.size[i] = 2 * m_->geom_size[3 * box_geom_ + i];
  b.mass = m_->body_mass[box_body_];
  return b;
}

double World::robot_contact_force() const {
  double total = 0;
  for (int i = 0; i < d_->ncon; ++i) {
    const mjContact& c = d_->contact[i];
    if (!is_robot_geom(c.geom1) && !is_robot_geom(c.geom2)) continue;
    mjtNum f[6];
    mj_contactForce(m_, d_, i, f);
    total += std::abs(f[0]);
  }
  return total;
}

double World::finger_speed() const {
  return std::max(std::abs(d_->qvel[finger_dof_[0]]), std::abs(d_->qvel[finger_dof_[1]]));
}

double World::floor_z() const {
  // A box geom: its centre plus its half height (the floor lies flat).
  return d_->geom_xpos[3 * floor_geom_ + 2] + m_->geom_size[3 * floor_geom_ + 2];
}

bool World::box_between_fingers() const {
  bool left = false, right = false;
  for (int i = 0; i < d_->ncon; ++i) {
    const mjContact& c = d_->contact[i];
    const bool box = c.geom1 == box_geom_ || c.geom2 == box_geom_;
    if (!box) continue;
    left = left || c.geom1 == pad_geom_[0] || c.geom2 == pad_geom_[0];
    right = right || c.geom1 == pad_geom_[1] || c.geom2 == pad_geom_[1];
  }
  return left && right;
}

}  // namespace exg::sim
