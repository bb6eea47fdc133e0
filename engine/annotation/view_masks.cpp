#include "engine/annotation/view_masks.h"

#include "engine/core/error.h"
#include "engine/core/progress.h"
#include "engine/perception/pixel_rays.h"
#include "engine/perception/point_search.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>

namespace pomeseg::annotation {
namespace {

/// The surface pixel (u, v) of `view` shows, in the map's frame; nullopt without a return beyond `minDepth`.
std::optional<Eigen::Vector3f> seenSurface(const CapturedView& view, const perception::PixelRays& rays, int u, int v,
                                           double minDepth) {
  const double z = view.depth.at(u, v) * view.intrinsics.depthScale;
  if (!(z > minDepth)) {
    return std::nullopt;
  }
  const Eigen::Vector2f& r = rays.at(u, v);
  return (view.pose * Eigen::Vector3d(r.x() * z, r.y() * z, z)).cast<float>();
}

}  // namespace

double InstanceInView::visibleFraction() const {
  return amodalPixels > 0 ? std::min(1.0, static_cast<double>(visiblePixels) / static_cast<double>(amodalPixels)) : 0.0;
}

/// The labelled points (class ≠ 0, finite) in a kd-tree, with their indices in the map.
struct LabelledSurface::Index {
  std::vector<std::uint32_t> ids;
  std::vector<Eigen::Vector3f> points;
  std::unique_ptr<perception::PointSearch> search;
  float limit = 0.0F;  ///< squared tolerance
};

LabelledSurface::LabelledSurface(const core::PointCloud& map, const core::PointLabels& labels, double tolerance)
    : labels_(labels), index_(std::make_unique<Index>()) {
  if (labels.size() != map.size() || !labels.valid()) {
    throw core::InputError("labels", "have " + std::to_string(labels.size()) + " entries for a map of " +
                                         std::to_string(map.size()) + " points");
  }
  if (!(tolerance > 0.0)) {
    throw core::InputError("surface tolerance", "must be positive");
  }
  index_->limit = static_cast<float>(tolerance * tolerance);
  for (std::uint32_t i = 0; i < map.size(); ++i) {
    if (labels.classes[i] != 0 && map.points[i].allFinite()) {
      index_->ids.push_back(i);
      index_->points.push_back(map.points[i]);
    }
  }
  index_->search = std::make_unique<perception::PointSearch>(index_->points);
}

LabelledSurface::~LabelledSurface() = default;

std::int64_t LabelledSurface::nearest(const Eigen::Vector3f& p) const {
  std::uint32_t k = 0;
  float squared = 0.0F;
  if (!index_->search->nearest(p, k, squared) || squared > index_->limit) {
    return -1;
  }
  return index_->ids[k];
}

ViewMasks propagateToView(const LabelledSurface& surface, const std::vector<InstanceShape>& shapes,
                          const CapturedView& view, const ViewMaskOptions& options, const std::stop_token& stop) {
  const core::CameraIntrinsics& k = view.intrinsics;
  if (view.depth.width != k.width || view.depth.height != k.height || view.depth.channels != 1) {
    throw core::InputError("view " + std::to_string(view.index),
                           "depth is " + std::to_string(view.depth.width) + "×" + std::to_string(view.depth.height) +
                               ", its intrinsics say " + std::to_string(k.width) + "×" + std::to_string(k.height));
  }
  const perception::PixelRays rays(k);
  const int w = k.width;
  const int h = k.height;
  ViewMasks out;
  out.view = view.index;
  out.classes = core::ImageU16(w, h);
  out.instances = core::ImageU16(w, h);
  const core::PointLabels& labels = surface.labels();
  // The surface each pixel saw, in the map's frame (NaN: no return).
  std::vector<Eigen::Vector3f> seen(static_cast<std::size_t>(w) * h, Eigen::Vector3f::Constant(NAN));
  perception::parallelFor(static_cast<std::size_t>(h), options.threads, [&](std::size_t begin, std::size_t end, int) {
    for (auto v = static_cast<int>(begin); v < static_cast<int>(end); ++v) {
      if (stop.stop_requested()) {
        return;
      }
      for (int u = 0; u < w; ++u) {
        const std::optional<Eigen::Vector3f> p = seenSurface(view, rays, u, v, options.minDepth);
        if (!p) {
          continue;
        }
        seen[static_cast<std::size_t>(v) * w + u] = *p;
        const std::int64_t i = surface.nearest(*p);
        if (i >= 0) {
          out.classes.at(u, v) = labels.classes[static_cast<std::size_t>(i)];
          out.instances.at(u, v) = labels.instances[static_cast<std::size_t>(i)];
        }
      }
    }
  });
  core::throwIfStopRequested(stop);
  // Amodal masks (each sphere's projection), and the fill of unexplained pixels on an instance's skin.
  const Eigen::Matrix3d toCamera = view.pose.rotation().transpose();
  std::map<std::uint16_t, InstanceInView> objects;
  std::map<std::uint16_t, std::vector<std::uint8_t>> amodal;  ///< each shape's amodal pixels, row-major
  std::map<std::uint16_t, const InstanceShape*> shapeOf;
  for (const InstanceShape& shape : shapes) {
    const Eigen::Vector3d c = toCamera * (shape.centre - view.pose.translation());
    if (c.z() <= shape.radius || !(shape.radius > 0.0)) {
      continue;  // behind the camera, or the camera inside it
    }
    const double cosLimit = std::sqrt(1.0 - shape.radius * shape.radius / c.squaredNorm());
    const Eigen::Vector3d axis = c.normalized();
    std::vector<std::uint8_t>& inside = amodal[shape.instance];
    inside.assign(static_cast<std::size_t>(w) * h, 0);
    for (int v = 0; v < h; ++v) {
      for (int u = 0; u < w; ++u) {
        const Eigen::Vector2f& r = rays.at(u, v);  // the ray meets the sphere
        inside[static_cast<std::size_t>(v) * w + u] =
            Eigen::Vector3d(r.x(), r.y(), 1.0).normalized().dot(axis) >= cosLimit ? 1 : 0;
      }
    }
    shapeOf[shape.instance] = &shape;
    InstanceInView& object = objects[shape.instance];
    object.instance = shape.instance;
    object.classId = shape.classId;
    object.amodal = encodeMask(w, h, [&](int u, int v) { return inside[static_cast<std::size_t>(v) * w + u] != 0; });
    object.amodalPixels = object.amodal.area();
    for (int v = 0; v < h; ++v) {
      for (int u = 0; u < w; ++u) {
        const std::size_t pixel = static_cast<std::size_t>(v) * w + u;
        if (out.classes.at(u, v) != 0 || !seen[pixel].allFinite() || inside[pixel] == 0) {
          continue;
        }
        const double off = std::abs((seen[pixel].cast<double>() - shape.centre).norm() - shape.radius);
        if (off <= options.fillTolerance) {
          out.classes.at(u, v) = shape.classId;
          out.instances.at(u, v) = shape.instance;
        }
      }
    }
  }
  // Rim growth into unexplained pixels inside the neighbour instance's amodal mask.
  if (options.rimPixels > 0 && !amodal.empty()) {
    for (int pass = 0; pass < options.rimPixels; ++pass) {
      const core::ImageU16 before = out.instances;
      for (int v = 0; v < h; ++v) {
        for (int u = 0; u < w; ++u) {
          if (out.classes.at(u, v) != 0) {
            continue;
          }
          const std::size_t pixel = static_cast<std::size_t>(v) * w + u;
          for (const auto& [du, dv] : {std::pair{-1, 0}, {1, 0}, {0, -1}, {0, 1}}) {
            if (!before.contains(u + du, v + dv)) {
              continue;
            }
            const std::uint16_t neighbour = before.at(u + du, v + dv);
            const auto mask = amodal.find(neighbour);
            if (neighbour == 0 || mask == amodal.end() || mask->second[pixel] == 0) {
              continue;
            }
            const InstanceShape& shape = *shapeOf.at(neighbour);
            const bool unexplained = !seen[pixel].allFinite() ||
                                     std::abs((seen[pixel].cast<double>() - shape.centre).norm() - shape.radius) <=
                                         2.0 * options.fillTolerance;
            if (unexplained) {
              out.classes.at(u, v) = shape.classId;
              out.instances.at(u, v) = neighbour;
              break;
            }
          }
        }
      }
    }
  }
  // Visible masks of every instance in the view.
  std::map<std::uint16_t, std::uint16_t> classOf;
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const std::uint16_t instance = out.instances.at(u, v);
      if (instance != 0) {
        classOf.emplace(instance, out.classes.at(u, v));
      }
    }
  }
  for (const auto& [instance, classId] : classOf) {
    InstanceInView& object = objects[instance];
    object.instance = instance;
    if (object.classId == 0) {
      object.classId = classId;
    }
  }
  for (auto& [instance, object] : objects) {
    const std::uint16_t id = instance;
    object.visible = encodeMask(w, h, [&](int u, int v) { return out.instances.at(u, v) == id; });
    object.visiblePixels = object.visible.area();
    if (object.visiblePixels > 0 || object.amodalPixels > 0) {
      out.objects.push_back(std::move(object));
    }
  }
  return out;
}

struct MapPixelPicker::Impl {
  std::vector<Eigen::Vector3f> points;
  std::unique_ptr<perception::PointSearch> search;
};

MapPixelPicker::MapPixelPicker(const core::PointCloud& map) : impl_(std::make_unique<Impl>()) {
  impl_->points = map.points;
  impl_->search = std::make_unique<perception::PointSearch>(impl_->points);
}

MapPixelPicker::~MapPixelPicker() = default;

std::vector<std::uint32_t> MapPixelPicker::pointsAt(const CapturedView& view,
                                                    const std::vector<std::pair<int, int>>& pixels,
                                                    double tolerance) const {
  const perception::PixelRays rays(view.intrinsics);
  std::vector<std::uint32_t> out;
  for (const auto& [u, v] : pixels) {
    if (!view.depth.contains(u, v)) {
      continue;
    }
    const std::optional<Eigen::Vector3f> p = seenSurface(view, rays, u, v, 0.0);
    std::uint32_t index = 0;
    float squared = 0.0F;
    if (p && impl_->search->nearest(*p, index, squared) && squared <= tolerance * tolerance) {
      out.push_back(index);
    }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

}  // namespace pomeseg::annotation
