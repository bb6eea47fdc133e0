/// @brief Real RGB-D frames for the perception tests, recovered from the organised real clouds.
#pragma once

#include "engine/core/image.h"
#include "engine/core/intrinsics.h"
#include "engine/core/point_cloud.h"
#include "engine/io/cloud_reader.h"
#include "tests/support/test_paths.h"

#include <Eigen/Dense>

#include <cmath>

namespace pomeseg::perception::test {

/// A real Kinect-class frame: the depth (mm, uint16), colour and the intrinsics that generated the
/// organised cloud (fitted by least squares from x = (u - cx) z / fx, y = (v - cy) z / fy).
struct RealFrame {
  core::PointCloud cloud;  ///< organised, NaN where no depth
  core::ImageU16 depthMm;
  core::ImageRgb8 color;
  core::CameraIntrinsics intrinsics;
};

inline RealFrame realFrame(const std::string& relative) {
  io::CloudReadOptions keep;
  keep.keepNonFinite = true;
  RealFrame f;
  f.cloud = io::readCloud(pomeseg::test::testData(relative), keep).cloud;
  const int w = static_cast<int>(f.cloud.width);
  const int h = static_cast<int>(f.cloud.height);
  f.depthMm = core::ImageU16(w, h, 1, 0);
  f.color = core::ImageRgb8(w, h, 3, 0);
  // x / z = u / fx - cx / fx: a line in u; the same for y / z in v.
  Eigen::Matrix2d au = Eigen::Matrix2d::Zero();
  Eigen::Vector2d bu = Eigen::Vector2d::Zero();
  Eigen::Matrix2d av = Eigen::Matrix2d::Zero();
  Eigen::Vector2d bv = Eigen::Vector2d::Zero();
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const auto i = static_cast<std::size_t>(v) * w + u;
      const Eigen::Vector3f& p = f.cloud.points[i];
      if (!p.allFinite() || p.z() <= 0.F) {
        continue;
      }
      f.depthMm.at(u, v) = static_cast<std::uint16_t>(std::lround(p.z() * 1000.F));
      if (f.cloud.hasColors()) {
        f.color.at(u, v, 0) = f.cloud.colors[i].r;
        f.color.at(u, v, 1) = f.cloud.colors[i].g;
        f.color.at(u, v, 2) = f.cloud.colors[i].b;
      }
      const Eigen::Vector2d ru(u, 1.0);
      au += ru * ru.transpose();
      bu += ru * (p.x() / p.z());
      const Eigen::Vector2d rv(v, 1.0);
      av += rv * rv.transpose();
      bv += rv * (p.y() / p.z());
    }
  }
  const Eigen::Vector2d lu = au.ldlt().solve(bu);
  const Eigen::Vector2d lv = av.ldlt().solve(bv);
  f.intrinsics.width = w;
  f.intrinsics.height = h;
  f.intrinsics.fx = 1.0 / lu[0];
  f.intrinsics.cx = -lu[1] / lu[0];
  f.intrinsics.fy = 1.0 / lv[0];
  f.intrinsics.cy = -lv[1] / lv[0];
  f.intrinsics.depthScale = 0.001;
  return f;
}

}  // namespace pomeseg::perception::test
