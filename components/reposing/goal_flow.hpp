// Goal flow, the originating work's measure of how far an object is from its goal:
// the mean distance between the object's points under its pose and under the goal
// pose. A fitted box has no preferred sign for its axes, so the box's own
// symmetries (half turns about its axes) count as the same pose. No DDS.
//
// Frames in names, as X_AB is the pose of frame B in frame A and p_A a point in A:
// W the world, B the box as it lies, G the box at its goal.
#pragma once
#include <vector>

#include <Eigen/Geometry>

namespace exg::reposing {

// The object's points in the box's own frame (p_B).
struct ObjectPoints {
  std::vector<Eigen::Vector3d> local;
};

// At most `max_points` of the world points `xyz` (x0 y0 z0 x1 ...), evenly strided,
// expressed in the frame of the box at X_WB.
ObjectPoints object_points(const std::vector<float>& xyz, const Eigen::Isometry3d& X_WB, int max_points = 200);

// The mean distance (m) between the points with the box at X_WB and at its goal X_WG,
// the smallest over the box's symmetries. 0 for no points.
double goal_flow(const ObjectPoints& points, const Eigen::Isometry3d& X_WB, const Eigen::Isometry3d& X_WG);

// The goal among X_WG's symmetric equivalents (turned half about one of the box's
// axes) that is nearest X_WB in goal flow: the one goal_flow measures against.
Eigen::Isometry3d nearest_goal(const ObjectPoints& points, const Eigen::Isometry3d& X_WB, const Eigen::Isometry3d& X_WG);

// The goal's resting pose X_WG moved over the floor to where the box at X_WB is (the
// goal's height and orientation, the box's x and y): the goal wherever the box has
// ended up.
Eigen::Isometry3d goal_at(const Eigen::Isometry3d& X_WG, const Eigen::Isometry3d& X_WB);

}  // namespace exg::reposing

namespace exg::reposing {

// Perception fits each observation's box afresh, with its axes in no fixed order.
// This re-expresses the box at X_WB with edge lengths `size` so that its axes come
// in the order of `reference_size`'s (each axis matched to the edge of nearest
// length), right-handed; `aligned_size` receives the reordered lengths.
Eigen::Isometry3d align_axes(const Eigen::Isometry3d& X_WB, const Eigen::Vector3d& size,
                             const Eigen::Vector3d& reference_size, Eigen::Vector3d* aligned_size = nullptr);

}  // namespace exg::reposing
