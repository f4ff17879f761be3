// A depth sensor model: what a real active-stereo RGB-D camera does to the perfect
// depth MuJoCo renders. Applied to each camera image before it becomes points:
//   - axial noise growing with the square of depth (stereo: sigma_z = z^2 s / (f b)),
//   - lateral noise at depth edges (an edge pixel reads a neighbour's depth),
//   - missing pixels in the stereo shadow beside a near edge, on surfaces seen at
//     grazing angles, and a few at random,
//   - quantisation to the sensor's depth unit,
//   - an extrinsic calibration error per camera and episode: the image is taken from
//     where the camera is, but turned into points from where we believe it is.
// Seeded: the same seed gives the same noise, bit for bit. No DDS.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "components/sim/cameras.hpp"
#include "components/sim/depth_sensor.hpp"

namespace exg::sim {

// Applies the model's pixel effects (noise, edges, missing pixels, quantisation) to
// `image.depth`, drawing from `seed`. Nothing happens when the model is disabled.
void apply_depth_noise(CameraImage& image, const DepthSensorModel& model, uint64_t seed);

// Moves `image`'s pose (position, rotation) to where a camera calibrated with the
// model's error believes it is; `seed` picks the error (one per camera and episode).
void apply_calibration_error(CameraImage& image, const DepthSensorModel& model, uint64_t seed);

// What the cameras report at sim time `time_s` of episode `episode_seed`, given the
// rendered images: pixel effects drawn afresh for each camera and moment, the
// calibration error once per camera and episode. The same arguments give the same
// images, whatever else has been captured.
std::vector<CameraImage> sense(std::vector<CameraImage> images, const DepthSensorModel& model, uint64_t episode_seed,
                               double time_s);

}  // namespace exg::sim
