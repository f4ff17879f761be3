#include "components/reposer_learned/policy.hpp"

#include <algorithm>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "planners/primitives.hpp"

namespace exg::reposer_learned {

std::string policy_metadata(const PolicySettings& s) {
  return nlohmann::json{{"object_points", s.observation.object_points},
                        {"background_points", s.observation.background_points},
                        {"background_radius_m", s.observation.background_radius_m},
                        {"motion_m", s.scale.motion_m}}
      .dump();
}

PolicySettings policy_settings(const std::string& metadata) {
  try {
    const auto j = nlohmann::json::parse(metadata);
    PolicySettings s;
    s.observation.object_points = j.at("object_points");
    s.observation.background_points = j.at("background_points");
    s.observation.background_radius_m = j.at("background_radius_m");
    s.scale.motion_m = j.at("motion_m");
    return s;
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error("the checkpoint does not say how its policy observes and acts: " + std::string(e.what()));
  }
}

reposer_mpc::PushAction push_of(const Observation& obs, int point, const std::array<float, 3>& motion,
                                const ActionScale& scale) {
  if (point < 0 || point >= obs.object_points) throw std::out_of_range("an action must be at an object point");
  reposer_mpc::PushAction a;
  a.contact = obs.contacts[static_cast<std::size_t>(point)];
  a.normal = obs.normals[static_cast<std::size_t>(point)];
  for (int i = 0; i < 3; ++i) a.motion[i] = scale.motion_m * std::clamp<double>(motion[static_cast<std::size_t>(i)], -1, 1);
  a.motion = planners::motion_above_floor(a.contact, a.motion);
  return a;
}

}  // namespace exg::reposer_learned
