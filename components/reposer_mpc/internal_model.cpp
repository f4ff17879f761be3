#include "components/reposer_mpc/internal_model.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <mujoco/mjxmacro.h>

#include "planners/primitives.hpp"

namespace exg::reposer_mpc {

namespace {

constexpr double kHandMass = 1.0;          // kg; the servos, not the mass, set how it moves
constexpr double kYawStiffness = 200;      // N m / rad
const Eigen::Vector3d kHandAway(0.5, 0.0, 0.8);  // high above the bin, touching nothing
constexpr int kXmlDigits = 9;              // significant digits of the numbers the model's XML writes
// Contacts are the model's only constraints, each of at most condim 4 (the box's): 4 rows
// in an elliptic cone, 6 in a pyramidal one (two per tangent direction). mj_makeData
// clears arrays of njmax^2 for every thread's data in every decision, so njmax is what
// contacts can use and no more (600 cost 9 ms a data); MuJoCo drops the rows past it.
int max_constraint_rows(mjtCone cone) { return (cone == mjCONE_PYRAMIDAL ? 6 : 4) * InternalModel::kMaxContacts; }

// mjData are made again and again, threads times models a decision (six on two cores),
// for models with the same sizes (only the box's size and the physics differ): making
// one maps and clears fresh memory, and that was 6% of a decision's CPU. A data freed
// goes here, and a data for a model with the same sizes (every count MuJoCo lays a data
// out by) is reset from it instead: mj_resetData clears all of it but the scratch stack,
// which a fresh data leaves uninitialised too, so nothing of its last model is left
// that a step reads.
class DataPool {
 public:
  // The counts MuJoCo lays a data out by.
  static std::vector<int> sizes_of(const mjModel* m) {
    std::vector<int> out;
#define X(name) out.push_back(m->name);
    MJMODEL_INTS
#undef X
    return out;
  }
  mjData* take(const mjModel* m, const std::vector<int>& want) {
    mjData* d = nullptr;
    {
      std::lock_guard lock(mutex_);
      for (auto it = free_.begin(); it != free_.end(); ++it)
        if (it->first == want) {
          d = it->second;
          free_.erase(it);
          break;
        }
    }
    if (!d) return mj_makeData(m);
    mj_resetData(m, d);  // outside the lock: the other threads are making theirs
    return d;
  }
  void give(const std::vector<int>& sizes, mjData* d) {
    {
      std::lock_guard lock(mutex_);
      const auto same = std::count_if(free_.begin(), free_.end(), [&](const auto& f) { return f.first == sizes; });
      if (static_cast<std::size_t>(same) < kept_) {
        free_.emplace_back(sizes, d);
        return;
      }
    }
    mj_deleteData(d);
  }

 private:
  // One decision's worth of each size: three models on every thread. A model of other
  // counts (the other friction cone, say, after a live switch or in a bench that times
  // both) keeps its own, rather than finding the pool full of the first's.
  const std::size_t kept_ = 3 * std::max(1u, std::thread::hardware_concurrency());
  std::mutex mutex_;
  std::vector<std::pair<std::vector<int>, mjData*>> free_;
};

// Never destroyed: a decision still running on another thread at exit gives its data
// back after static destructors have run.
DataPool& data_pool() {
  static DataPool* pool = new DataPool;
  return *pool;
}

const char* geom_type_name(int type) {
  switch (type) {
    case mjGEOM_PLANE: return "plane";
    case mjGEOM_SPHERE: return "sphere";
    case mjGEOM_CAPSULE: return "capsule";
    case mjGEOM_ELLIPSOID: return "ellipsoid";
    case mjGEOM_CYLINDER: return "cylinder";
    case mjGEOM_BOX: return "box";
    default: return nullptr;
  }
}

void write_geom(std::ostringstream& x, int type, const double size[3], const Eigen::Isometry3d& pose,
                double friction, const char* extra = "") {
  const char* name = geom_type_name(type);
  if (!name) return;  // meshes and height fields are not in our scene
  const Eigen::Quaterniond q(pose.linear());
  const Eigen::Vector3d& p = pose.translation();
  x << "<geom type=\"" << name << "\" size=\"" << size[0] << ' ' << size[1] << ' ' << size[2] << "\" pos=\"" << p.x()
    << ' ' << p.y() << ' ' << p.z() << "\" quat=\"" << q.w() << ' ' << q.x() << ' ' << q.y() << ' ' << q.z()
    << "\" friction=\"" << friction << " 0.005 0.0001\" " << extra << "/>\n";
}

double yaw_of(const Eigen::Isometry3d& tcp) {
  const Eigen::Vector3d x = tcp.linear().col(0);
  return std::atan2(x.y(), x.x());
}

}  // namespace

const char* cone_name(mjtCone cone) {
  switch (cone) {
    case mjCONE_ELLIPTIC: return "elliptic";
    case mjCONE_PYRAMIDAL: return "pyramidal";
  }
  throw std::invalid_argument("no such friction cone: " + std::to_string(static_cast<int>(cone)));
}

mjtCone cone_named(const std::string& name) {
  for (const mjtCone cone : {mjCONE_ELLIPTIC, mjCONE_PYRAMIDAL})
    if (name == cone_name(cone)) return cone;
  throw std::invalid_argument("no such friction cone: \"" + name + "\" (elliptic or pyramidal)");
}

InternalModel::InternalModel(const std::vector<StaticGeom>& statics, const std::vector<planners::PlacedShape>& hand,
                             const Eigen::Vector3d& box_size, const NominalPhysics& physics, double timestep_s,
                             mjtCone cone)
    : box_size_(box_size), physics_(physics) {
  if (!box_size.allFinite() || box_size.minCoeff() <= 0) throw std::runtime_error("the box size must be positive");
  const double mass = physics.density * box_size.prod();
  const double stiffness = physics.pusher_stiffness;
  const double damping = 2 * std::sqrt(stiffness * kHandMass);  // critically damped servos
  std::ostringstream x;
  x.precision(kXmlDigits);
  x << "<mujoco model=\"reposer_internal\">\n"
    << "<option timestep=\"" << timestep_s << "\" gravity=\"0 0 -9.81\" cone=\"" << cone_name(cone)
    << "\" impratio=\"10\"/>\n"
    << "<size njmax=\"" << max_constraint_rows(cone) << "\" nconmax=\"" << kMaxContacts << "\" nstack=\"" << kStack
    << "\"/>\n<worldbody>\n";
  for (const auto& s : statics) write_geom(x, s.type, s.size, s.pose, physics.friction, "condim=\"3\"");
  // The box's own friction is low, as in models/scene.xml: MuJoCo takes the larger of
  // two geoms' frictions, so the floor's and the pads' decide.
  x << "<body name=\"box\" pos=\"0 0 1\"><freejoint/>\n";
  const double half[3] = {box_size.x() / 2, box_size.y() / 2, box_size.z() / 2};
  std::ostringstream mass_attr;
  mass_attr << "condim=\"4\" mass=\"" << mass << "\"";
  write_geom(x, mjGEOM_BOX, half, Eigen::Isometry3d::Identity(), 0.2, mass_attr.str().c_str());
  x << "</body>\n";
  // The hand: slides along world x, y, z and a turn about world z. Its body frame is
  // the TCP's pointing down at yaw 0, i.e. a half turn about x from the world's.
  x << "<body name=\"hand\" pos=\"0 0 0\">\n<inertial pos=\"0 0 0\" mass=\"" << kHandMass
    << "\" diaginertia=\"0.01 0.01 0.01\"/>\n";
  const char* slides[3][2] = {{"hand_x", "1 0 0"}, {"hand_y", "0 1 0"}, {"hand_z", "0 0 1"}};
  for (const auto& j : slides)
    x << "<joint name=\"" << j[0] << "\" type=\"slide\" axis=\"" << j[1] << "\" damping=\"" << damping << "\"/>\n";
  x << "<joint name=\"hand_yaw\" type=\"hinge\" axis=\"0 0 1\" damping=\"" << 2 * std::sqrt(kYawStiffness * 0.01)
    << "\"/>\n";
  const Eigen::Isometry3d down(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()));
  for (const auto& s : hand) write_geom(x, s.type, s.size, down * s.pose, physics.pad_friction, "condim=\"3\"");
  x << "</body>\n</worldbody>\n<actuator>\n";
  for (int i = 0; i < 3; ++i) {
    x << "<position joint=\"" << slides[i][0] << "\" kp=\"" << stiffness << "\"";
    // Sideways only: the arm presses down far harder than its wrist pushes sideways.
    if (i < 2 && physics.pusher_max_force_N > 0)
      x << " forcelimited=\"true\" forcerange=\"" << -physics.pusher_max_force_N << ' ' << physics.pusher_max_force_N
        << "\"";
    x << "/>\n";
  }
  x << "<position joint=\"hand_yaw\" kp=\"" << kYawStiffness << "\"/>\n</actuator>\n</mujoco>\n";
  const std::string xml = x.str();

  mjVFS vfs;
  mj_defaultVFS(&vfs);
  mj_makeEmptyFileVFS(&vfs, "internal.xml", static_cast<int>(xml.size()));
  const int f = mj_findFileVFS(&vfs, "internal.xml");
  std::memcpy(vfs.filedata[f], xml.data(), xml.size());
  char error[1024] = "";
  m_ = mj_loadXML("internal.xml", &vfs, error, sizeof error);
  mj_deleteVFS(&vfs);
  if (!m_) throw std::runtime_error(std::string("the reposer's internal model does not compile: ") + error);
  box_body_ = mj_name2id(m_, mjOBJ_BODY, "box");
  hand_body_ = mj_name2id(m_, mjOBJ_BODY, "hand");
  const int hand_x = mj_name2id(m_, mjOBJ_JOINT, "hand_x");
  hand_qpos_ = m_->jnt_qposadr[hand_x];
  hand_dof_ = m_->jnt_dofadr[hand_x];
}

InternalModel::InternalModel(const InternalModel& like, const NominalPhysics& physics)
    : m_(mj_copyModel(nullptr, check_like(like, physics).m_)),
      box_body_(like.box_body_),
      hand_body_(like.hand_body_),
      hand_qpos_(like.hand_qpos_),
      hand_dof_(like.hand_dof_),
      box_size_(like.box_size_),
      physics_(physics) {
  // The numbers as the XML writes them, so as the compiler reads them: kXmlDigits, the
  // mass six (its attribute is written apart, at the stream's default precision).
  auto as_written = [](double v, int digits = kXmlDigits) {
    std::ostringstream x;
    x.precision(digits);
    x << v;
    return std::stod(x.str());
  };
  const double friction = as_written(physics.friction);
  for (int g = 0; g < m_->ngeom; ++g)
    if (m_->geom_bodyid[g] == 0) m_->geom_friction[3 * g] = friction;  // the statics'; the pads' and the box's stay
  // The box's mass, and its inertia as the compiler makes it for a box of that mass.
  const double mass = as_written(physics.density * box_size_.prod(), 6);
  const double h[3] = {as_written(box_size_.x() / 2), as_written(box_size_.y() / 2), as_written(box_size_.z() / 2)};
  const double geom_inertia[3] = {mass * (h[1] * h[1] + h[2] * h[2]) / 3, mass * (h[0] * h[0] + h[2] * h[2]) / 3,
                                  mass * (h[0] * h[0] + h[1] * h[1]) / 3};
  m_->body_mass[box_body_] = mass;
  for (int i = 0; i < 3; ++i) m_->body_inertia[3 * box_body_ + i] = geom_inertia[i];
  const std::vector<int> sizes = DataPool::sizes_of(m_);
  mjData* d = data_pool().take(m_, sizes);
  mj_setConst(m_, d);
  data_pool().give(sizes, d);
}

const InternalModel& InternalModel::check_like(const InternalModel& like, const NominalPhysics& physics) {
  if (physics.pusher_stiffness != like.physics_.pusher_stiffness || physics.pad_friction != like.physics_.pad_friction ||
      physics.pusher_max_force_N != like.physics_.pusher_max_force_N)
    throw std::invalid_argument("a model like another one differs from it in friction and density only");
  if (!(physics.density > 0) || !(physics.friction >= 0))  // as the compiler refuses them
    throw std::invalid_argument("a model needs a positive density and a friction of at least 0");
  return like;
}

InternalModel::~InternalModel() { mj_deleteModel(m_); }

InternalModel::Data::Data(const InternalModel& model)
    : model_(model), sizes_(DataPool::sizes_of(model.m_)), d_(data_pool().take(model.m_, sizes_)) {}
InternalModel::Data::~Data() { data_pool().give(sizes_, d_); }

int InternalModel::Data::most_contacts() const { return d_->maxuse_con; }
int InternalModel::Data::most_stack() const { return d_->maxuse_stack; }

void InternalModel::Data::hold_hand(const Eigen::Vector3d& tcp, double yaw) {
  target_ = tcp;
  d_->ctrl[0] = tcp.x();
  d_->ctrl[1] = tcp.y();
  // The servo carries the hand's weight with this much offset.
  d_->ctrl[2] = tcp.z() + kHandMass * 9.81 / model_.physics_.pusher_stiffness;
  d_->ctrl[3] = yaw;
}

void InternalModel::Data::place_hand(const Eigen::Vector3d& tcp, double yaw) {
  for (int i = 0; i < 3; ++i) d_->qpos[model_.hand_qpos_ + i] = tcp(i);
  d_->qpos[model_.hand_qpos_ + 3] = yaw;
  for (int i = 0; i < 4; ++i) d_->qvel[model_.hand_dof_ + i] = 0;
  hold_hand(tcp, yaw);
}

void InternalModel::Data::start(const Eigen::Isometry3d& pose, double settle_s) {
  const mjModel* m = model_.m_;
  mj_resetData(m, d_);
  const int q = m->jnt_qposadr[m->body_jntadr[model_.box_body_]];
  const Eigen::Quaterniond r(pose.linear());
  for (int i = 0; i < 3; ++i) d_->qpos[q + i] = pose.translation()(i);
  d_->qpos[q + 3] = r.w();
  d_->qpos[q + 4] = r.x();
  d_->qpos[q + 5] = r.y();
  d_->qpos[q + 6] = r.z();
  place_hand(kHandAway, 0);
  const int steps = static_cast<int>(std::ceil(settle_s / m->opt.timestep));
  for (int k = 0; k < steps; ++k) mj_step(m, d_);
}

void InternalModel::Data::step(const RolloutOptions& o) {
  mj_step(model_.m_, d_);
  if (o.observer && ++steps_ % std::max(1, o.observe_every) == 0)
    o.observer(d_->time, box_pose(), Eigen::Vector3d(d_->qpos + model_.hand_qpos_));
}

bool InternalModel::Data::run_to(const Eigen::Vector3d& to, double yaw, const RolloutOptions& o, bool guarded) {
  const mjModel* m = model_.m_;
  const Eigen::Vector3d from = target_;
  const double length = (to - from).norm();
  const int steps = std::max(1, static_cast<int>(std::ceil(length / o.speed_mps / m->opt.timestep)));
  for (int k = 1; k <= steps; ++k) {
    hold_hand(from + (to - from) * (static_cast<double>(k) / steps), yaw);
    step(o);
    if (!guarded) continue;
    const Eigen::Vector3d tcp(d_->qpos + model_.hand_qpos_);
    if ((o.give_up_lag_m > 0 && (target_ - tcp).norm() > o.give_up_lag_m) ||
        (o.give_up_force_N > 0 && hand_contact_force() > o.give_up_force_N)) {
      hold_hand(tcp, yaw);  // the arm holds where it is, as the sim's push does when it aborts
      return false;
    }
  }
  return true;
}

// As the sim's robot_contact_force: the normal forces of every contact the hand is in.
double InternalModel::Data::hand_contact_force() const {
  const mjModel* m = model_.m_;
  double total = 0;
  for (int i = 0; i < d_->ncon; ++i) {
    const mjContact& c = d_->contact[i];
    if (m->geom_bodyid[c.geom1] != model_.hand_body_ && m->geom_bodyid[c.geom2] != model_.hand_body_) continue;
    mjtNum f[6];
    mj_contactForce(m, d_, i, f);
    total += std::abs(f[0]);
  }
  return total;
}

bool InternalModel::Data::push(const PushAction& a, const RolloutOptions& o) {
  const mjModel* m = model_.m_;
  const Eigen::Isometry3d at = planners::push_contact_tcp(a.contact, a.motion);
  const double yaw = yaw_of(at);
  // Start just off the contact, still, as the real approach arrives there.
  place_hand(at.translation() + o.standoff_m * a.normal.normalized(), yaw);
  const bool done = run_to(at.translation(), yaw, o, true) && run_to(at.translation() + a.motion, yaw, o, true);
  // Straight up from wherever the push ended (the executive lifts off a blocked push too).
  run_to(target_ + Eigen::Vector3d(0, 0, o.retreat_m), yaw, o);
  // The arm then leaves for its home pose before the next look: whatever only the
  // hand held up falls now.
  place_hand(kHandAway, yaw);
  // Settle until the box is still, at most `settle_s`.
  const int dof = m->jnt_dofadr[m->body_jntadr[model_.box_body_]];
  const int steps = static_cast<int>(std::ceil(o.settle_s / m->opt.timestep));
  for (int k = 0; k < steps; ++k) {
    step(o);
    double v = 0;
    for (int i = 0; i < 6; ++i) v = std::max(v, std::abs(d_->qvel[dof + i]));
    if (k > 10 && v < 0.005) break;
  }
  return !done;
}

Eigen::Isometry3d InternalModel::Data::box_pose() const {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  const int b = model_.box_body_;
  for (int r = 0; r < 3; ++r) {
    T.translation()(r) = d_->xpos[3 * b + r];
    for (int c = 0; c < 3; ++c) T.linear()(r, c) = d_->xmat[9 * b + 3 * r + c];
  }
  return T;
}

void InternalModel::Data::save() {
  const mjModel* m = model_.m_;
  saved_.assign(d_->qpos, d_->qpos + m->nq);
  saved_.insert(saved_.end(), d_->qvel, d_->qvel + m->nv);
  saved_.insert(saved_.end(), d_->qacc_warmstart, d_->qacc_warmstart + m->nv);
  saved_.insert(saved_.end(), d_->ctrl, d_->ctrl + m->nu);
  saved_.push_back(d_->time);
}

void InternalModel::Data::start_as(const Data& other) {
  if (&other.model_ != &model_) throw std::logic_error("start_as() from another model's data");
  saved_ = other.saved_;
  restore();
}

void InternalModel::Data::restore() {
  const mjModel* m = model_.m_;
  if (saved_.empty()) throw std::logic_error("restore() before save()");
  const mjtNum* s = saved_.data();
  std::copy(s, s + m->nq, d_->qpos);
  s += m->nq;
  std::copy(s, s + m->nv, d_->qvel);
  s += m->nv;
  std::copy(s, s + m->nv, d_->qacc_warmstart);
  s += m->nv;
  std::copy(s, s + m->nu, d_->ctrl);
  s += m->nu;
  d_->time = *s;
  mj_forward(m, d_);
}

}  // namespace exg::reposer_mpc
