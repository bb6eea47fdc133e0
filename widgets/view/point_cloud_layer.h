/// @brief PointCloudLayer: the VTK actors showing one core::PointCloud, with colouring and level of detail.
#pragma once

#include "engine/annotation/screen_selection.h"
#include "engine/core/point_cloud.h"
#include "widgets/view/color_mode.h"

#include <QColor>

#include <vtkNew.h>
#include <vtkSmartPointer.h>

#include <cstddef>
#include <memory>
#include <optional>

class vtkActor;
class vtkLookupTable;
class vtkPolyData;
class vtkPolyDataMapper;
class vtkRenderer;
class vtkStaticPointLocator;

namespace pomeseg::widgets {

/// Two actors over the same cloud: the full cloud, and a random subset of at most
/// `lodBudget` points shown while the camera moves (llvmpipe renders ~1M points in ~0.3 s), built on the first
/// moving frame after the cloud changed.
/// A cloud of more than `nearestPerPixelAbove` points (50k) draws, of either set, only the point
/// nearest the camera in each pixel (fitToView, nearestPerPixel): the frame looks the same and
/// costs what the covered pixels cost.
///
/// Threading: GUI thread only. The cloud is shared read-only with whoever produced it.
class PointCloudLayer {
 public:
  explicit PointCloudLayer(vtkRenderer* renderer);
  ~PointCloudLayer();
  PointCloudLayer(const PointCloudLayer&) = delete;
  PointCloudLayer& operator=(const PointCloudLayer&) = delete;

  /// Replaces the shown cloud (non-finite points are skipped). nullptr clears the layer.
  void setCloud(std::shared_ptr<const core::PointCloud> cloud);
  /// Re-reads the colours of these cloud points (the cloud was recoloured in place).
  void refreshColors(const std::vector<std::uint32_t>& cloudIndices);
  [[nodiscard]] const std::shared_ptr<const core::PointCloud>& cloud() const { return cloud_; }
  /// Points drawn at full detail (finite points of the cloud).
  [[nodiscard]] std::size_t shownPoints() const;
  /// Points drawn while the camera moves (the subset is built on the first moving frame).
  [[nodiscard]] std::size_t lodPoints() const;
  /// Points the full-detail frame draws: shownPoints(), or fewer once fitToView kept each pixel's nearest.
  [[nodiscard]] std::size_t drawnPoints() const;

  /// Before a frame seen through `projection`: a cloud above nearestPerPixelAbove draws, of the points of the
  /// detail shown (all, or the subset while the camera moves), each pixel's nearest. Nothing to do when neither the
  /// camera, the viewport, the detail nor the cloud changed.
  void fitToView(const annotation::ScreenProjection& projection);

  void setColorMode(ColorMode mode);
  [[nodiscard]] ColorMode colorMode() const { return mode_; }
  /// The mode actually used (Rgb falls back to Height for a cloud without colour).
  [[nodiscard]] ColorMode effectiveColorMode() const;
  void setUniformColor(const QColor& color);
  void setUpAxis(UpAxis axis);  ///< which coordinate "height" colours by

  /// Point size in physical pixels.
  void setPointSize(double pixels);

  void setLodBudget(std::size_t points);
  [[nodiscard]] std::size_t lodBudget() const { return lodBudget_; }
  /// Clouds of more points draw each pixel's nearest only (a huge value: always every point).
  void setNearestPerPixelAbove(std::size_t points);
  /// Shows the subset (true) or the full cloud (false). No-op when the cloud fits the budget.
  void setLowDetail(bool low);
  [[nodiscard]] bool lowDetail() const { return lowDetail_; }

  /// Index into cloud()->points of the shown point nearest to `world`, within `maxDistance`.
  [[nodiscard]] std::optional<std::size_t> nearestPoint(const Eigen::Vector3d& world, double maxDistance) const;

  /// Bounds of the shown points (empty when no cloud).
  [[nodiscard]] core::Bounds bounds() const { return bounds_; }

 private:
  void rebuild();
  /// Builds the subset drawn while the camera moves (once per rebuild, on the first moving frame).
  void buildLod();
  void applyColoring();

  vtkRenderer* renderer_;
  std::shared_ptr<const core::PointCloud> cloud_;
  std::vector<std::size_t> shownToCloud_;  ///< shown point index -> cloud index
  std::vector<std::size_t> lodToCloud_;    ///< the LOD subset's cloud indices (ascending)
  vtkNew<vtkPolyData> full_;
  vtkNew<vtkPolyData> lod_;
  vtkNew<vtkPolyDataMapper> fullMapper_;
  vtkNew<vtkPolyDataMapper> lodMapper_;
  vtkNew<vtkActor> fullActor_;
  vtkNew<vtkActor> lodActor_;
  vtkNew<vtkLookupTable> heightColors_;
  mutable vtkSmartPointer<vtkStaticPointLocator> locator_;
  core::Bounds bounds_;
  ColorMode mode_ = ColorMode::Rgb;
  UpAxis upAxis_ = UpAxis::PlusZ;
  QColor uniform_{200, 200, 200};
  std::size_t lodBudget_ = 200'000;
  std::size_t fitAbove_ = 50'000;
  bool lowDetail_ = false;
  bool lodBuilt_ = false;  ///< buildLod ran since the last rebuild
  /// The view a poly's vertices were last fitted to (nullopt: every point is a vertex).
  struct FittedView {
    Eigen::Matrix4d worldToClip;
    int width = 0;
    int height = 0;
    bool operator==(const FittedView&) const = default;
  };
  std::optional<FittedView> fullFitted_;
  std::optional<FittedView> lodFitted_;
};

}  // namespace pomeseg::widgets
