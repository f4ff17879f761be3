// The clouds shared_memory_test and its peer process exchange: the n-th of `points`
// points, each value derived from n and its place, so a reader can check every byte.
#pragma once
#include <cstddef>
#include <cstdint>

#include "exg/msg/types.hpp"

namespace exg::testing {

inline msg::PointCloud shm_cloud(uint32_t n, size_t points) {
  msg::PointCloud c;
  c.header.stamp.sec = static_cast<int32_t>(n);
  c.header.frame_id = "world";
  c.points.resize(3 * points);
  c.normals.resize(3 * points);
  for (size_t i = 0; i < c.points.size(); ++i) {
    c.points[i] = static_cast<float>(n) + 1e-3f * static_cast<float>(i % 1000);
    c.normals[i] = -c.points[i];
  }
  c.camera_origins = {{1.0, 2.0, static_cast<double>(n)}};
  return c;
}

}  // namespace exg::testing
