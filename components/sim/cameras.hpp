// The scene's depth cameras, rendered offscreen through OSMesa (no display), and
// the conversion of a depth image to metric points in the world frame.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

namespace exg::sim {

struct CameraImage {
  std::string name;
  int width = 0, height = 0;
  std::vector<uint8_t> rgb;   // row-major, top row first, 3 bytes a pixel
  std::vector<float> depth;   // metric depth along the optical axis, m; 0 where nothing was hit
  double fovy_deg = 45;
  double position[3]{};       // camera origin, world frame
  double rotation[9]{};       // camera-to-world, row-major; camera looks along -z, y up
};

class DepthCameras {
 public:
  // Renders the model's cameras `names` (all when empty) at width x height.
  // @throws std::runtime_error when OSMesa cannot make a context, a camera is
  //         unknown, or the size exceeds the model's offscreen buffer.
  DepthCameras(const mjModel* model, int width, int height, const std::vector<std::string>& names = {});
  ~DepthCameras();
  DepthCameras(const DepthCameras&) = delete;
  DepthCameras& operator=(const DepthCameras&) = delete;

  // Renders every camera for the state in `data`. Call from one thread at a time.
  std::vector<CameraImage> render(const mjData* data);
  const std::vector<std::string>& names() const { return names_; }

 private:
  struct Gl;
  std::unique_ptr<Gl> gl_;
  const mjModel* m_;
  int width_, height_;
  std::vector<std::string> names_;
  std::vector<int> ids_;
};

// World-frame xyz of every pixel with depth in (0, max_depth_m], flattened.
std::vector<float> depth_to_points(const CameraImage& image, double max_depth_m);

}  // namespace exg::sim
