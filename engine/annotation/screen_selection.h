/// @brief Screen-space selection of points: brush, box and lasso over the projected cloud, optionally only the visible
/// ones.
#pragma once

#include "engine/core/point_cloud.h"

#include <Eigen/Geometry>

#include <cstdint>
#include <optional>
#include <vector>

namespace pomeseg::annotation {

/// How the view maps the base frame to the screen: `worldToClip` to OpenGL clip coordinates
/// (NDC x, y, z in [-1, 1] after the divide), a viewport of `width` x `height` pixels with y down.
struct ScreenProjection {
  Eigen::Matrix4d worldToClip = Eigen::Matrix4d::Identity();
  int width = 1;
  int height = 1;

  /// `world`'s normalised device coordinates (x right, y up, in [-1, 1] inside the view); nullopt behind the camera.
  [[nodiscard]] std::optional<Eigen::Vector2d> ndc(const Eigen::Vector3d& world) const {
    const Eigen::Vector4d clip = worldToClip * world.homogeneous();
    if (!(clip.w() > 1e-9)) {
      return std::nullopt;
    }
    return Eigen::Vector2d(clip.x() / clip.w(), clip.y() / clip.w());
  }
  /// `world`'s position on the viewport in pixels (y down); nullopt behind the camera.
  [[nodiscard]] std::optional<Eigen::Vector2d> pixel(const Eigen::Vector3d& world) const {
    const auto n = ndc(world);
    if (!n) {
      return std::nullopt;
    }
    return Eigen::Vector2d((n->x() + 1.0) * 0.5 * width, (1.0 - n->y()) * 0.5 * height);
  }
};

/// The rendered depth (window z in [0, 1], 1 = nothing) of the whole viewport, row 0 at the
/// BOTTOM (OpenGL's order, as vtkRenderWindow::GetZbufferData returns it).
struct DepthImage {
  int width = 0;
  int height = 0;
  std::vector<float> depth;
  [[nodiscard]] bool empty() const { return depth.empty(); }
};

struct SelectionShape {
  enum class Kind { Brush, Box, Lasso };
  Kind kind = Kind::Brush;
  std::vector<Eigen::Vector2f> path;  ///< Brush: the stroke's cursor positions; Box: two corners; Lasso: the polygon
  float radius = 10.0F;               ///< Brush: pixels around each position
};

struct SelectionOptions {
  /// Only points not hidden behind the rendered surface: a point is visible when it is at most
  /// `depthTolerance` metres (along the view direction) behind the nearest rendered surface at
  /// its pixel or a neighbour's.
  bool visibleOnly = true;
  float depthTolerance = 0.01F;
};

/// The indices (ascending) of the finite points of `cloud` inside `shape` on the screen and in
/// front of the camera. Threading: pure; safe from any thread.
[[nodiscard]] std::vector<std::uint32_t> selectOnScreen(const core::PointCloud& cloud,
                                                        const ScreenProjection& projection, const SelectionShape& shape,
                                                        const SelectionOptions& options = {},
                                                        const DepthImage* depth = nullptr);

/// The point nearest on screen to `position` among those within `radius` pixels of it (visible
/// ones only when `options.visibleOnly` and a depth image are given); ties go to the nearer one.
[[nodiscard]] std::optional<std::uint32_t> pointAtScreen(const core::PointCloud& cloud,
                                                         const ScreenProjection& projection,
                                                         const Eigen::Vector2f& position, float radius,
                                                         const SelectionOptions& options = {},
                                                         const DepthImage* depth = nullptr);

}  // namespace pomeseg::annotation
