#include "engine/annotation/view_masks.h"

#include "engine/core/error.h"
#include "engine/core/progress.h"
#include "engine/perception/pixel_rays.h"
#include "engine/perception/point_search.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <unordered_map>
#include <unordered_set>

namespace pomeseg::annotation {
namespace {

using CellKey = std::uint64_t;

/// 21 bits per axis around a large offset: ±2 km at millimetre cells is more than any map.
CellKey keyOf(std::int64_t x, std::int64_t y, std::int64_t z) {
  constexpr std::int64_t kOffset = 1 << 20;
  const auto wrap = [](std::int64_t v) { return static_cast<CellKey>((v + kOffset) & 0x1FFFFF); };
  return wrap(x) | (wrap(y) << 21U) | (wrap(z) << 42U);
}

}  // namespace

double InstanceInView::visibleFraction() const {
  return amodalPixels > 0 ? std::min(1.0, static_cast<double>(visiblePixels) / static_cast<double>(amodalPixels)) : 0.0;
}

/// Cells of `tolerance` holding the labelled points (sorted by cell), and the set of cells within one cell of any
/// point (one lookup rejects the pixels far from every label).
struct LabelledSurface::Grid {
  double cell = 0.006;
  std::vector<std::uint32_t> order;  ///< labelled point indices sorted by cell
  std::unordered_map<CellKey, std::pair<std::uint32_t, std::uint32_t>> ranges;
  std::unordered_set<CellKey> near;

  [[nodiscard]] std::array<std::int64_t, 3> cellOf(const Eigen::Vector3f& p) const {
    return {static_cast<std::int64_t>(std::floor(p.x() / cell)), static_cast<std::int64_t>(std::floor(p.y() / cell)),
            static_cast<std::int64_t>(std::floor(p.z() / cell))};
  }
};

LabelledSurface::LabelledSurface(const core::PointCloud& map, const core::PointLabels& labels, double tolerance)
    : map_(map), labels_(labels), grid_(std::make_unique<Grid>()) {
  if (labels.size() != map.size() || !labels.valid()) {
    throw core::InputError("labels", "have " + std::to_string(labels.size()) + " entries for a map of " +
                                         std::to_string(map.size()) + " points");
  }
  if (!(tolerance > 0.0)) {
    throw core::InputError("surface tolerance", "must be positive");
  }
  grid_->cell = tolerance;
  std::vector<std::pair<CellKey, std::uint32_t>> keyed;
  for (std::uint32_t i = 0; i < map.size(); ++i) {
    if (labels.classes[i] == 0 || !map.points[i].allFinite()) {
      continue;
    }
    const auto c = grid_->cellOf(map.points[i]);
    keyed.emplace_back(keyOf(c[0], c[1], c[2]), i);
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dz = -1; dz <= 1; ++dz) {
          grid_->near.insert(keyOf(c[0] + dx, c[1] + dy, c[2] + dz));
        }
      }
    }
  }
  std::sort(keyed.begin(), keyed.end());
  grid_->order.reserve(keyed.size());
  for (std::size_t i = 0; i < keyed.size(); ++i) {
    if (i == 0 || keyed[i].first != keyed[i - 1].first) {
      grid_->ranges[keyed[i].first] = {static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(i)};
    }
    grid_->ranges[keyed[i].first].second = static_cast<std::uint32_t>(i + 1);
    grid_->order.push_back(keyed[i].second);
  }
}

LabelledSurface::~LabelledSurface() = default;

std::int64_t LabelledSurface::nearest(const Eigen::Vector3f& p) const {
  const auto c = grid_->cellOf(p);
  if (!grid_->near.contains(keyOf(c[0], c[1], c[2]))) {
    return -1;
  }
  const auto limit = static_cast<float>(grid_->cell * grid_->cell);
  float best = limit;
  std::int64_t found = -1;
  for (int dx = -1; dx <= 1; ++dx) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dz = -1; dz <= 1; ++dz) {
        const auto it = grid_->ranges.find(keyOf(c[0] + dx, c[1] + dy, c[2] + dz));
        if (it == grid_->ranges.end()) {
          continue;
        }
        for (std::uint32_t k = it->second.first; k < it->second.second; ++k) {
          const std::uint32_t i = grid_->order[k];
          const float d = (map_.points[i] - p).squaredNorm();
          if (d <= best) {
            best = d;
            found = i;
          }
        }
      }
    }
  }
  return found;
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
  const Eigen::Matrix3f rotation = view.pose.rotation().cast<float>();
  const Eigen::Vector3f translation = view.pose.translation().cast<float>();
  // The surface each pixel saw, in the map's frame (NaN: no return).
  std::vector<Eigen::Vector3f> seen(static_cast<std::size_t>(w) * h, Eigen::Vector3f::Constant(NAN));
  perception::parallelFor(static_cast<std::size_t>(h), options.threads, [&](std::size_t begin, std::size_t end, int) {
    for (auto v = static_cast<int>(begin); v < static_cast<int>(end); ++v) {
      if (stop.stop_requested()) {
        return;
      }
      for (int u = 0; u < w; ++u) {
        const double z = view.depth.at(u, v) * k.depthScale;
        if (!(z > options.minDepth)) {
          continue;
        }
        const Eigen::Vector2f& r = rays.at(u, v);
        const Eigen::Vector3f p = rotation * Eigen::Vector3f(r.x() * static_cast<float>(z),
                                                             r.y() * static_cast<float>(z), static_cast<float>(z)) +
                                  translation;
        const std::size_t pixel = static_cast<std::size_t>(v) * w + u;
        seen[pixel] = p;
        const std::int64_t i = surface.nearest(p);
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
  for (const InstanceShape& shape : shapes) {
    const Eigen::Vector3d c = toCamera * (shape.centre - view.pose.translation());
    if (c.z() <= shape.radius || !(shape.radius > 0.0)) {
      continue;  // behind the camera, or the camera inside it
    }
    const double cosLimit = std::sqrt(1.0 - shape.radius * shape.radius / c.squaredNorm());
    const Eigen::Vector3d axis = c.normalized();
    const auto inside = [&](int u, int v) {
      const Eigen::Vector2f& r = rays.at(u, v);
      return Eigen::Vector3d(r.x(), r.y(), 1.0).normalized().dot(axis) >= cosLimit;  // the ray meets the sphere
    };
    InstanceInView& object = objects[shape.instance];
    object.instance = shape.instance;
    object.classId = shape.classId;
    object.amodal = encodeMask(w, h, inside);
    object.amodalPixels = object.amodal.area();
    for (int v = 0; v < h; ++v) {
      for (int u = 0; u < w; ++u) {
        const std::size_t pixel = static_cast<std::size_t>(v) * w + u;
        if (out.classes.at(u, v) != 0 || !seen[pixel].allFinite() || !inside(u, v)) {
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
  if (options.rimPixels > 0 && !objects.empty()) {
    std::map<std::uint16_t, std::vector<std::uint8_t>> amodal;
    std::map<std::uint16_t, const InstanceShape*> shapeOf;
    for (const InstanceShape& shape : shapes) {
      shapeOf[shape.instance] = &shape;
    }
    for (const auto& [instance, object] : objects) {
      if (object.amodalPixels > 0) {
        amodal[instance] = decodeMask(object.amodal);
      }
    }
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
  const core::CameraIntrinsics& k = view.intrinsics;
  const perception::PixelRays rays(k);
  std::vector<std::uint32_t> out;
  for (const auto& [u, v] : pixels) {
    if (!view.depth.contains(u, v)) {
      continue;
    }
    const double z = view.depth.at(u, v) * k.depthScale;
    if (!(z > 0.0)) {
      continue;
    }
    const Eigen::Vector2f& r = rays.at(u, v);
    const Eigen::Vector3d p = view.pose * Eigen::Vector3d(r.x() * z, r.y() * z, z);
    std::uint32_t index = 0;
    float squared = 0.0F;
    if (impl_->search->nearest(p.cast<float>(), index, squared) && squared <= tolerance * tolerance) {
      out.push_back(index);
    }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

}  // namespace pomeseg::annotation
