/// @brief Per-view 2D labels from one labelled 3D map: class and instance images (what each camera saw), amodal
/// masks (each apple's whole projected surface), boxes and visible fractions.
#pragma once

#include "engine/annotation/coco_rle.h"
#include "engine/core/image.h"
#include "engine/core/intrinsics.h"
#include "engine/core/point_cloud.h"
#include "engine/core/point_labels.h"
#include "engine/core/pose.h"

#include <Eigen/Core>

#include <cstdint>
#include <memory>
#include <stop_token>
#include <vector>

namespace pomeseg::annotation {

/// One captured view: its depth (raw units, intrinsics.depthScale) and where its camera was in the map's frame.
struct CapturedView {
  int index = 0;
  core::ImageU16 depth;
  core::CameraIntrinsics intrinsics;
  core::Pose pose = core::Pose::Identity();  ///< camera optical frame in the map's frame (the run's registered pose)
};

/// The shape of an apple instance whose amodal mask is wanted (its reconstructed sphere).
struct InstanceShape {
  std::uint16_t instance = 0;
  std::uint16_t classId = 0;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double radius = 0.0;
};

struct ViewMaskOptions {
  /// m: a pixel takes the label of the nearest labelled map point within this of the surface its depth shows (the
  /// map's voxels and the camera's noise: 3 mm voxels, a few mm of noise at 0.4 m).
  double surfaceTolerance = 0.006;
  /// m: a pixel no labelled point explains, whose surface lies within this of an instance's sphere and inside its
  /// amodal mask, is filled with that instance (apple skin the colour filter dropped: shadows, highlights).
  double fillTolerance = 0.006;
  /// Passes of rim growth: a pixel left unexplained — no depth (grazing returns at a fruit's rim are lost), or a
  /// surface within twice fillTolerance of the sphere — beside an instance's pixel and inside its amodal mask takes
  /// it, one pixel ring per pass. 1: on tuning seeds 1–5 (trellis-demo, 5 views) it lifted the visible IoU from
  /// 0.90–0.92 to 0.95–0.96 and brought the visible-fraction error's median from 0.03–0.07 to 0.01–0.03; 2 did no
  /// better.
  int rimPixels = 1;
  double minDepth = 0.05;  ///< m; nearer depth is no return
  int threads = 0;         ///< 0 = all cores
};

/// One instance as one view shows it.
struct InstanceInView {
  std::uint16_t instance = 0;
  std::uint16_t classId = 0;
  RleMask visible;
  RleMask amodal;  ///< empty counts when the instance has no shape
  std::uint64_t visiblePixels = 0;
  std::uint64_t amodalPixels = 0;
  /// visiblePixels / amodalPixels (0 when no amodal mask), at most 1.
  [[nodiscard]] double visibleFraction() const;
};

/// What one view shows of the labelled map.
struct ViewMasks {
  int view = 0;
  core::ImageU16 classes;               ///< class id per pixel, 0 where no labelled surface was seen
  core::ImageU16 instances;             ///< instance id per pixel (visible), 0 for stuff and unlabelled
  std::vector<InstanceInView> objects;  ///< by instance id; instances with a visible or amodal pixel
};

/// The labelled points of a map (class ≠ 0) in a kd-tree (perception::PointSearch), for the nearest-labelled-point
/// queries of many views: build it once per map. Threading: immutable after construction; queries from many threads.
class LabelledSurface {
 public:
  /// Throws core::InputError when `labels` does not have one entry per point of `map`.
  LabelledSurface(const core::PointCloud& map, const core::PointLabels& labels, double tolerance);
  ~LabelledSurface();
  LabelledSurface(const LabelledSurface&) = delete;
  LabelledSurface& operator=(const LabelledSurface&) = delete;

  /// The point nearest `p` among the labelled ones within the tolerance, or −1.
  [[nodiscard]] std::int64_t nearest(const Eigen::Vector3f& p) const;
  [[nodiscard]] const core::PointLabels& labels() const { return labels_; }

 private:
  struct Index;
  const core::PointLabels& labels_;
  std::unique_ptr<Index> index_;
};

/// The map points behind pixels of a view, for fixing a view's mask in 2D: the fix goes back to the 3D labels.
/// Threading: immutable after construction; queries from many threads.
class MapPixelPicker {
 public:
  explicit MapPixelPicker(const core::PointCloud& map);
  ~MapPixelPicker();
  MapPixelPicker(const MapPixelPicker&) = delete;
  MapPixelPicker& operator=(const MapPixelPicker&) = delete;

  /// For each pixel (u, v) of `pixels` with depth in `view`, the map point nearest the surface it shows, within
  /// `tolerance` (m); each point once, in increasing order. Pixels outside the image or without depth are skipped.
  [[nodiscard]] std::vector<std::uint32_t> pointsAt(const CapturedView& view,
                                                    const std::vector<std::pair<int, int>>& pixels,
                                                    double tolerance = 0.006) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The labels seen by `view`: each pixel with depth is back-projected to the surface the camera saw and takes the
/// class and instance of the nearest labelled point within the surface's tolerance — so a label shows only where its
/// surface was the one seen (occluders take their own). Pixels left over whose surface lies within fillTolerance of
/// an instance's sphere, inside that instance's amodal mask, take it. Each shape in `shapes` gives an amodal mask:
/// the pixels whose ray meets its sphere. Throws core::InputError for a depth image that does not match its
/// intrinsics; core::Cancelled on a stop request.
[[nodiscard]] ViewMasks propagateToView(const LabelledSurface& surface, const std::vector<InstanceShape>& shapes,
                                        const CapturedView& view, const ViewMaskOptions& options = {},
                                        const std::stop_token& stop = {});

}  // namespace pomeseg::annotation
