#include "components/sim/cameras.hpp"

#include <GL/osmesa.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace exg::sim {

struct DepthCameras::Gl {
  OSMesaContext context = nullptr;
  std::vector<unsigned char> framebuffer;  // OSMesa's own colour buffer (unused: MuJoCo renders offscreen)
  mjvScene scene;
  mjrContext render;
  mjvOption option;
  std::vector<float> depth_raw;
};

DepthCameras::DepthCameras(const mjModel* model, int width, int height, const std::vector<std::string>& names)
    : gl_(std::make_unique<Gl>()), m_(model), width_(width), height_(height) {
  if (width <= 0 || height <= 0 || width > model->vis.global.offwidth || height > model->vis.global.offheight)
    throw std::runtime_error("camera resolution " + std::to_string(width) + "x" + std::to_string(height) +
                             " must be positive and within the model's offscreen buffer " +
                             std::to_string(model->vis.global.offwidth) + "x" +
                             std::to_string(model->vis.global.offheight));
  if (names.empty()) {
    for (int i = 0; i < model->ncam; ++i) names_.push_back(mj_id2name(model, mjOBJ_CAMERA, i));
  } else {
    names_ = names;
  }
  for (const auto& n : names_) {
    const int id = mj_name2id(model, mjOBJ_CAMERA, n.c_str());
    if (id < 0) throw std::runtime_error("unknown camera '" + n + "'");
    ids_.push_back(id);
  }
  gl_->context = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
  if (!gl_->context) throw std::runtime_error("OSMesa: cannot create a context");
  gl_->framebuffer.resize(4 * 64 * 64);
  if (!OSMesaMakeCurrent(gl_->context, gl_->framebuffer.data(), GL_UNSIGNED_BYTE, 64, 64))
    throw std::runtime_error("OSMesa: cannot make the context current");
  mjv_defaultScene(&gl_->scene);
  mjr_defaultContext(&gl_->render);
  mjv_defaultOption(&gl_->option);
  mjv_makeScene(model, &gl_->scene, 2000);
  mjr_makeContext(model, &gl_->render, mjFONTSCALE_100);
  mjr_setBuffer(mjFB_OFFSCREEN, &gl_->render);
  // A depth camera needs no shadows or reflections, and software GL is slow at them.
  gl_->scene.flags[mjRND_SHADOW] = 0;
  gl_->scene.flags[mjRND_REFLECTION] = 0;
  gl_->scene.flags[mjRND_SKYBOX] = 0;
  gl_->option.sitegroup[0] = 0;  // hide sites such as the TCP marker
  gl_->depth_raw.resize(static_cast<std::size_t>(width) * height);
}

DepthCameras::~DepthCameras() {
  if (gl_->context) {
    OSMesaMakeCurrent(gl_->context, gl_->framebuffer.data(), GL_UNSIGNED_BYTE, 64, 64);
    mjr_freeContext(&gl_->render);
    mjv_freeScene(&gl_->scene);
    OSMesaDestroyContext(gl_->context);
  }
}

std::vector<CameraImage> DepthCameras::render(const mjData* data) {
  OSMesaMakeCurrent(gl_->context, gl_->framebuffer.data(), GL_UNSIGNED_BYTE, 64, 64);
  mjr_setBuffer(mjFB_OFFSCREEN, &gl_->render);
  const double extent = m_->stat.extent;
  const double znear = m_->vis.map.znear * extent, zfar = m_->vis.map.zfar * extent;
  const mjrRect viewport{0, 0, width_, height_};
  std::vector<CameraImage> out;
  std::vector<uint8_t> rgb_raw(static_cast<std::size_t>(3) * width_ * height_);
  for (std::size_t c = 0; c < ids_.size(); ++c) {
    mjvCamera cam;
    mjv_defaultCamera(&cam);
    cam.type = mjCAMERA_FIXED;
    cam.fixedcamid = ids_[c];
    mjv_updateScene(m_, const_cast<mjData*>(data), &gl_->option, nullptr, &cam, mjCAT_ALL, &gl_->scene);
    mjr_render(viewport, &gl_->scene, &gl_->render);
    mjr_readPixels(rgb_raw.data(), gl_->depth_raw.data(), viewport, &gl_->render);

    CameraImage img;
    img.name = names_[c];
    img.width = width_;
    img.height = height_;
    img.fovy_deg = m_->cam_fovy[ids_[c]];
    for (int i = 0; i < 3; ++i) img.position[i] = data->cam_xpos[3 * ids_[c] + i];
    for (int i = 0; i < 9; ++i) img.rotation[i] = data->cam_xmat[9 * ids_[c] + i];
    img.rgb.resize(rgb_raw.size());
    img.depth.resize(gl_->depth_raw.size());
    // OpenGL rows start at the bottom; images start at the top.
    for (int r = 0; r < height_; ++r) {
      const int src = height_ - 1 - r;
      std::copy_n(rgb_raw.data() + 3 * src * width_, 3 * width_, img.rgb.data() + 3 * r * width_);
      for (int x = 0; x < width_; ++x) {
        const float d = gl_->depth_raw[src * width_ + x];
        // MuJoCo's depth buffer is non-linear in [0, 1]; 1 is the far plane (nothing hit).
        img.depth[r * width_ + x] = d >= 1.0f ? 0.0f : static_cast<float>(znear / (1 - d * (1 - znear / zfar)));
      }
    }
    out.push_back(std::move(img));
  }
  return out;
}

std::vector<float> depth_to_points(const CameraImage& img, double max_depth_m) {
  std::vector<float> xyz;
  xyz.reserve(img.depth.size());
  const double f = 0.5 * img.height / std::tan(img.fovy_deg * M_PI / 360.0);
  const double* R = img.rotation;
  for (int r = 0; r < img.height; ++r) {
    for (int c = 0; c < img.width; ++c) {
      const double z = img.depth[r * img.width + c];
      if (z <= 0 || z > max_depth_m) continue;
      // Camera frame: x right, y up, looking along -z; image rows grow downwards.
      const double xc = (c + 0.5 - 0.5 * img.width) / f * z;
      const double yc = (0.5 * img.height - (r + 0.5)) / f * z;
      const double zc = -z;
      for (int i = 0; i < 3; ++i)
        xyz.push_back(static_cast<float>(img.position[i] + R[3 * i] * xc + R[3 * i + 1] * yc + R[3 * i + 2] * zc));
    }
  }
  return xyz;
}

}  // namespace exg::sim
