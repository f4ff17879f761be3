// Goal flow, the originating work's measure of how far an object is from its goal:
// the mean distance between the object's points under its pose and under the goal
// pose. A fitted box has no preferred sign for its axes, so the box's own
// symmetries (half turns about its axes) count as the same pose. No DDS.
#pragma once
#include <vector>

#include <Eigen/Geometry>

namespace exg::reposing {

// The object's points, in the frame of the box at `pose`.
struct ObjectPoints {
  std::vector<Eigen::Vector3d> local;
};

// At most `max_points` of the world points `xyz` (x0 y0 z0 x1 ...), evenly strided,
// expressed in the frame of `pose`.
ObjectPoints object_points(const std::vector<float>& xyz, const Eigen::Isometry3d& pose, int max_points = 200);

// The mean distance (m) between the points under `pose` and under `goal`, the
// smallest over the box's symmetries. 0 for no points.
double goal_flow(const ObjectPoints& points, const Eigen::Isometry3d& pose, const Eigen::Isometry3d& goal);

// The goal among `goal`'s symmetric equivalents (`goal` turned half about one of the
// box's axes) that is nearest `pose` in goal flow: the one goal_flow measures against.
Eigen::Isometry3d nearest_goal(const ObjectPoints& points, const Eigen::Isometry3d& pose, const Eigen::Isometry3d& goal);

// `goal`'s resting pose moved over the floor to where `pose` is (same height and
// orientation, `pose`'s x and y): the goal wherever the box has ended up.
Eigen::Isometry3d goal_at(const Eigen::Isometry3d& goal, const Eigen::Isometry3d& pose);

}  // namespace exg::reposing

namespace exg::reposing {

// Perception fits each observation's box afresh, with its axes in no fixed order.
// This re-expresses the box at `pose` with edge lengths `size` so that its axes come
// in the order of `reference_size`'s (each axis matched to the edge of nearest
// length), right-handed; `aligned_size` receives the reordered lengths.
Eigen::Isometry3d align_axes(const Eigen::Isometry3d& pose, const Eigen::Vector3d& size,
                             const Eigen::Vector3d& reference_size, Eigen::Vector3d* aligned_size = nullptr);

}  // namespace exg::reposing
