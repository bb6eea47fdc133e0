#include "engine/annotation/screen_selection.h"

#include <algorithm>
#include <cmath>

namespace pomeseg::annotation {
namespace {

/// Even-odd rule.
bool insidePolygon(const std::vector<Eigen::Vector2f>& polygon, float x, float y) {
  bool inside = false;
  for (std::size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
    const Eigen::Vector2f& a = polygon[i];
    const Eigen::Vector2f& b = polygon[j];
    if ((a.y() > y) != (b.y() > y) && x < (b.x() - a.x()) * (y - a.y()) / (b.y() - a.y()) + a.x()) {
      inside = !inside;
    }
  }
  return inside;
}

/// Squared distance from p to the segment ab.
float segmentDistance2(const Eigen::Vector2f& p, const Eigen::Vector2f& a, const Eigen::Vector2f& b) {
  const Eigen::Vector2f ab = b - a;
  const float len2 = ab.squaredNorm();
  const float t = len2 > 0.0F ? std::clamp((p - a).dot(ab) / len2, 0.0F, 1.0F) : 0.0F;
  return (a + t * ab - p).squaredNorm();
}

}  // namespace

std::vector<std::uint32_t> selectOnScreen(const core::PointCloud& cloud, const ScreenProjection& projection,
                                          const SelectionShape& shape, const SelectionOptions& options,
                                          const DepthImage* depth) {
  std::vector<std::uint32_t> out;
  if (shape.path.empty() || projection.width <= 0 || projection.height <= 0) {
    return out;
  }
  // The shape's screen bounds: points outside are rejected after the projection alone.
  Eigen::Vector2f lo = shape.path.front();
  Eigen::Vector2f hi = lo;
  for (const auto& p : shape.path) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  if (shape.kind == SelectionShape::Kind::Brush) {
    lo.array() -= shape.radius;
    hi.array() += shape.radius;
  }
  const float r2 = shape.radius * shape.radius;
  const Eigen::Matrix4f m = projection.worldToClip.cast<float>();
  const auto w = static_cast<float>(projection.width);
  const auto h = static_cast<float>(projection.height);
  const bool useDepth = options.visibleOnly && depth != nullptr && depth->width == projection.width &&
                        depth->height == projection.height && !depth->empty();
  // Perspective: clip z = a·w + b for every point (w = the distance along the view axis), so a
  // depth-buffer value maps back to a distance: w = b / (z_ndc − a). Orthographic (w constant):
  // window depths are linear already and compared as they are, scaled by the depth range.
  const Eigen::Vector3f zRow = m.block<1, 3>(2, 0).transpose();
  const Eigen::Vector3f wRow = m.block<1, 3>(3, 0).transpose();
  const bool perspective = wRow.squaredNorm() > 1e-12F;
  const float a = perspective ? zRow.dot(wRow) / wRow.squaredNorm() : 0.0F;
  const float b = perspective ? m(2, 3) - a * m(3, 3) : 0.0F;
  const float orthoScale = perspective ? 0.0F : 0.5F * zRow.norm();  // window z per metre
  for (std::size_t i = 0; i < cloud.points.size(); ++i) {
    const Eigen::Vector3f& p = cloud.points[i];
    const Eigen::Vector4f c = m * p.homogeneous();
    if (!(c.w() > 1e-9F)) {
      continue;  // behind the camera (or NaN)
    }
    const float nx = c.x() / c.w();
    const float ny = c.y() / c.w();
    const float nz = c.z() / c.w();
    if (nz < -1.0F || nz > 1.0F) {
      continue;
    }
    const float sx = (nx + 1.0F) * 0.5F * w;
    const float sy = (1.0F - ny) * 0.5F * h;  // y down
    if (sx < lo.x() || sx > hi.x() || sy < lo.y() || sy > hi.y()) {
      continue;
    }
    const Eigen::Vector2f s(sx, sy);
    bool inside = false;
    switch (shape.kind) {
      case SelectionShape::Kind::Brush:
        if (shape.path.size() == 1) {
          inside = (s - shape.path.front()).squaredNorm() <= r2;
        } else {
          for (std::size_t k = 1; k < shape.path.size() && !inside; ++k) {
            inside = segmentDistance2(s, shape.path[k - 1], shape.path[k]) <= r2;
          }
        }
        break;
      case SelectionShape::Kind::Box:
        inside = true;  // the bounds test above is the box
        break;
      case SelectionShape::Kind::Lasso:
        inside = shape.path.size() >= 3 && insidePolygon(shape.path, sx, sy);
        break;
    }
    if (!inside) {
      continue;
    }
    if (useDepth) {
      const float windowZ = 0.5F * (nz + 1.0F);
      const int px = std::clamp(static_cast<int>(sx), 0, projection.width - 1);
      const int py = std::clamp(projection.height - 1 - static_cast<int>(sy), 0, projection.height - 1);
      // Points are drawn a few pixels wide: the nearest surface around the pixel decides.
      float nearest = 1.0F;
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const int qx = std::clamp(px + dx, 0, projection.width - 1);
          const int qy = std::clamp(py + dy, 0, projection.height - 1);
          nearest = std::min(nearest, depth->depth[static_cast<std::size_t>(qy) * depth->width + qx]);
        }
      }
      if (nearest < 1.0F) {
        if (perspective) {
          const float denominator = (2.0F * nearest - 1.0F) - a;
          const float surface = std::abs(denominator) > 1e-12F ? b / denominator : 0.0F;
          if (surface > 0.0F && c.w() > surface + options.depthTolerance) {
            continue;
          }
        } else if (windowZ > nearest + options.depthTolerance * orthoScale) {
          continue;
        }
      }
    }
    out.push_back(static_cast<std::uint32_t>(i));
  }
  return out;
}

std::optional<std::uint32_t> pointAtScreen(const core::PointCloud& cloud, const ScreenProjection& projection,
                                           const Eigen::Vector2f& position, float radius,
                                           const SelectionOptions& options, const DepthImage* depth) {
  SelectionShape disc;
  disc.kind = SelectionShape::Kind::Brush;
  disc.path = {position};
  disc.radius = radius;
  const std::vector<std::uint32_t> near = selectOnScreen(cloud, projection, disc, options, depth);
  const Eigen::Matrix4f m = projection.worldToClip.cast<float>();
  std::optional<std::uint32_t> best;
  float bestDistance = 0.0F;
  float bestDepth = 0.0F;
  for (const std::uint32_t i : near) {
    const Eigen::Vector4f c = m * cloud.points[i].homogeneous();
    const float x = (c.x() / c.w() + 1.0F) * 0.5F * static_cast<float>(projection.width);
    const float y = (1.0F - c.y() / c.w()) * 0.5F * static_cast<float>(projection.height);
    const float d2 = (Eigen::Vector2f(x, y) - position).squaredNorm();
    if (!best || d2 < bestDistance - 0.25F || (std::abs(d2 - bestDistance) <= 0.25F && c.w() < bestDepth)) {
      best = i;
      bestDistance = d2;
      bestDepth = c.w();
    }
  }
  return best;
}

}  // namespace pomeseg::annotation
