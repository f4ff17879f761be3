#include "components/reposing/reposer_component.hpp"

#include <algorithm>

#include "exg/msg/eigen.hpp"
#include "exg/msg/validate.hpp"

namespace exg::reposing {

ReposeProblem to_problem(const msg::ProposeRequest& r) {
  msg::require_propose(r);
  ReposeProblem p;
  p.X_WB = msg::from_msg(r.object.box_pose);
  p.box_size = msg::from_msg(r.object.box_size);
  p.surface = r.object.completed;
  p.surface_normals = r.object.completed_normals;
  p.floor_z = r.object.floor_z;
  p.X_WG = msg::from_msg(r.goal_pose);
  std::copy(r.joints.begin(), r.joints.end(), p.joints.begin());
  p.step = r.step;
  p.push_speed_mps = r.push_speed;
  p.push_standoff_m = r.push_standoff;
  p.rng_seed = r.rng_seed;
  return p;  // the reposer's propose() holds it to require_valid
}

msg::ProposeReply to_reply(const ReposeProposal& p, const std::string& kind, const std::string& component,
                           double decision_s) {
  msg::ProposeReply rep;
  rep.status.ok = true;
  rep.status.message = p.why_not;
  rep.found = p.found;
  rep.action = msg::ReposeAction{msg::to_msg(p.push.contact), msg::to_msg(p.push.normal), msg::to_msg(p.push.motion)};
  rep.reposer = kind;
  rep.component = component;
  rep.goal_flow_now = p.goal_flow_now;
  rep.predicted_goal_flow = p.predicted_goal_flow;
  rep.rollouts = static_cast<uint32_t>(p.candidates);
  rep.decision_time = decision_s;
  return rep;
}

}  // namespace exg::reposing
