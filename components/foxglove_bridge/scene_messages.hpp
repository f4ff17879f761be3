// exgrasp's messages in Foxglove's own schemas, for its 3-D panel: the clouds as
// foxglove.PointCloud, the fitted box, the goal pose, the grasps there and the
// planned path as foxglove.SceneUpdate, the arm's links as foxglove.FrameTransforms. JSON messages
// (Foxglove's "json" encoding, bytes as base64) with JSON schemas; every frame is
// "world" or a link's name. No DDS in here: the bridge component sends these.
#pragma once
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "exg/msg/types.hpp"

namespace exg::foxglove_bridge {

struct FoxgloveSchema {
  std::string name;        // "foxglove.PointCloud"
  std::string jsonschema;  // its JSON schema's text
};
const FoxgloveSchema& point_cloud_schema();
const FoxgloveSchema& scene_update_schema();
const FoxgloveSchema& frame_transforms_schema();

// Points x y z ... (float32, world frame) as a foxglove.PointCloud.
nlohmann::json point_cloud(const msg::Time& stamp, std::span<const float> xyz);
// The fitted box, where the pose reasoner wants it with the grasps that would hold it
// there (when `goal` is given and found), and the last planned path of the TCP (world
// frame; none when empty).
nlohmann::json scene_update(const msg::ObjectEstimate& object, const msg::GoalPose* goal,
                            const std::vector<Eigen::Vector3d>& planned_path);
// Each link's pose in the world, as a transform from "world".
nlohmann::json frame_transforms(const msg::Time& stamp,
                                const std::vector<std::pair<std::string, Eigen::Isometry3d>>& links);

}  // namespace exg::foxglove_bridge
