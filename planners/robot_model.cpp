#include "planners/robot_model.hpp"

#include <cmath>
#include <stdexcept>

namespace exg::planners {

namespace {

Eigen::Isometry3d pose_of(const mjtNum* pos, const mjtNum* mat) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    T.translation()(r) = pos[r];
    for (int c = 0; c < 3; ++c) T.linear()(r, c) = mat[3 * r + c];
  }
  return T;
}

}  // namespace

RobotModel::RobotModel(const std::string& robot_xml, const GripperFacts& gripper) : gripper_(gripper) {
  require_valid(gripper);
  char error[1024] = "";
  m_ = mj_loadXML(robot_xml.c_str(), nullptr, error, sizeof error);
  if (!m_) throw std::runtime_error("cannot load " + robot_xml + ": " + error);
  d_ = mj_makeData(m_);
  for (int i = 0; i < kDof; ++i) {
    const std::string name = "joint" + std::to_string(i + 1);
    const int j = mj_name2id(m_, mjOBJ_JOINT, name.c_str());
    if (j < 0) throw std::runtime_error(robot_xml + " has no joint '" + name + "'");
    qpos_[i] = m_->jnt_qposadr[j];
    dof_[i] = m_->jnt_dofadr[j];
    lower_[i] = m_->jnt_range[2 * j];
    upper_[i] = m_->jnt_range[2 * j + 1];
  }
  const char* fingers[] = {"finger_left", "finger_right"};
  for (int i = 0; i < 2; ++i) {
    const int j = mj_name2id(m_, mjOBJ_JOINT, fingers[i]);
    if (j < 0) throw std::runtime_error(robot_xml + " has no joint '" + fingers[i] + "'");
    finger_qpos_[i] = m_->jnt_qposadr[j];
  }
  tcp_site_ = mj_name2id(m_, mjOBJ_SITE, "tcp");
  if (tcp_site_ < 0) throw std::runtime_error(robot_xml + " has no site 'tcp'");
  for (int g = 0; g < m_->ngeom; ++g) {
    if (m_->geom_contype[g] == 0 && m_->geom_conaffinity[g] == 0) continue;  // visual only
    if (m_->body_weldid[m_->geom_bodyid[g]] == 0) continue;  // the base never moves: nothing to check
    CollisionGeom c;
    c.geom = g;
    c.body = m_->geom_bodyid[g];
    const char* n = mj_id2name(m_, mjOBJ_GEOM, g);
    c.name = n ? n : "geom" + std::to_string(g);
    c.type = m_->geom_type[g];
    for (int i = 0; i < 3; ++i) c.size[i] = m_->geom_size[3 * g + i];
    c.fingertip = c.name == "left_pad" || c.name == "right_pad";
    geoms_.push_back(c);
  }
  set(kHome);
}

RobotModel::~RobotModel() {
  mj_deleteData(d_);
  mj_deleteModel(m_);
}

bool RobotModel::within_limits(const Joints& q) const {
  for (int i = 0; i < kDof; ++i)
    if (!(q[i] >= lower_[i] && q[i] <= upper_[i])) return false;
  return true;
}

void RobotModel::set(const Joints& q, double finger_width_m) {
  for (int i = 0; i < kDof; ++i) d_->qpos[qpos_[i]] = q[i];
  for (int i = 0; i < 2; ++i) d_->qpos[finger_qpos_[i]] = finger_width_m / 2;
  mj_kinematics(m_, d_);
  mj_comPos(m_, d_);  // needed by mj_jacSite
}

Eigen::Isometry3d RobotModel::tcp() const {
  return pose_of(d_->site_xpos + 3 * tcp_site_, d_->site_xmat + 9 * tcp_site_);
}

Eigen::Isometry3d RobotModel::geom_pose(int geom) const {
  return pose_of(d_->geom_xpos + 3 * geom, d_->geom_xmat + 9 * geom);
}

std::vector<std::pair<std::string, Eigen::Isometry3d>> RobotModel::body_poses() const {
  std::vector<std::pair<std::string, Eigen::Isometry3d>> out;
  for (int b = 1; b < m_->nbody; ++b) {
    const char* name = mj_id2name(m_, mjOBJ_BODY, b);
    out.emplace_back(name ? name : "body" + std::to_string(b), pose_of(d_->xpos + 3 * b, d_->xmat + 9 * b));
  }
  return out;
}

Eigen::Matrix<double, 6, kDof> RobotModel::tcp_jacobian() {
  std::vector<mjtNum> jacp(3 * m_->nv), jacr(3 * m_->nv);
  mj_jacSite(m_, d_, jacp.data(), jacr.data(), tcp_site_);
  Eigen::Matrix<double, 6, kDof> J;
  for (int i = 0; i < kDof; ++i)
    for (int r = 0; r < 3; ++r) {
      J(r, i) = jacp[r * m_->nv + dof_[i]];
      J(r + 3, i) = jacr[r * m_->nv + dof_[i]];
    }
  return J;
}

bool RobotModel::solve_from(const Eigen::Isometry3d& target, Joints& q, const IkOptions& o) {
  const double lambda = 0.05;  // damping of the least squares
  for (int it = 0; it < o.max_iterations; ++it) {
    set(q);
    const Eigen::Isometry3d now = tcp();
    Eigen::Matrix<double, 6, 1> e;
    e.head<3>() = target.translation() - now.translation();
    const Eigen::AngleAxisd aa(target.linear() * now.linear().transpose());
    e.tail<3>() = aa.angle() * aa.axis();
    if (e.head<3>().norm() < o.position_tolerance_m && e.tail<3>().norm() < o.rotation_tolerance_rad) return true;
    const auto J = tcp_jacobian();
    const Eigen::Matrix<double, 6, 6> JJt = J * J.transpose() + lambda * lambda * Eigen::Matrix<double, 6, 6>::Identity();
    Eigen::Matrix<double, kDof, 1> dq = J.transpose() * JJt.ldlt().solve(e);
    const double step = dq.cwiseAbs().maxCoeff();
    if (step > 0.2) dq *= 0.2 / step;  // keep steps small so the linearisation holds
    for (int i = 0; i < kDof; ++i) q[i] = std::clamp(q[i] + dq(i), lower_[i], upper_[i]);
  }
  return false;
}

std::optional<Joints> RobotModel::inverse(const Eigen::Isometry3d& target, const Joints& seed, const IkOptions& o) {
  Joints q = seed;
  for (int i = 0; i < kDof; ++i) q[i] = std::clamp(q[i], lower_[i], upper_[i]);
  if (solve_from(target, q, o)) return q;
  std::mt19937_64 rng(o.seed);
  for (int r = 0; r < o.restarts; ++r) {
    for (int i = 0; i < kDof; ++i) {
      const double u = static_cast<double>(rng() >> 11) * 0x1.0p-53;
      q[i] = lower_[i] + u * (upper_[i] - lower_[i]);
    }
    if (solve_from(target, q, o)) return q;
  }
  return std::nullopt;
}

}  // namespace exg::planners
