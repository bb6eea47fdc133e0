#include "widgets/view/point_cloud_layer.h"

#include "engine/core/color_map.h"
#include "widgets/view/nearest_per_pixel.h"
#include "widgets/view/palette_table.h"

#include <vtkActor.h>
#include <vtkCellArray.h>
#include <vtkFloatArray.h>
#include <vtkIdTypeArray.h>
#include <vtkLookupTable.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkStaticPointLocator.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <array>
#include <numeric>
#include <random>
#include <tuple>

namespace pomeseg::widgets {
namespace {

constexpr const char* kRgbArray = "rgb";
constexpr const char* kHeightArray = "height";

/// Makes `poly`'s vertices `count` single points, whose point indices `fill(first, count)` writes.
template <typename Fill>
void setVertices(vtkPolyData* poly, vtkIdType count, const Fill& fill) {
  vtkNew<vtkIdTypeArray> connectivity;
  connectivity->SetNumberOfValues(count);
  fill(connectivity->GetPointer(0), count);
  vtkNew<vtkCellArray> verts;
  verts->SetData(1, connectivity);
  poly->SetVerts(verts);
}

/// Fills `poly` with the points `indices` of `cloud`, with rgb and height arrays; each point a vertex when
/// `everyPointAVertex`, otherwise no vertices yet (fitToView chooses them before the first frame).
void buildPolyData(const core::PointCloud& cloud, const std::vector<std::size_t>& indices, UpAxis up,
                   bool everyPointAVertex, vtkPolyData* poly) {
  const auto n = static_cast<vtkIdType>(indices.size());
  vtkNew<vtkPoints> points;
  points->SetDataTypeToFloat();
  points->SetNumberOfPoints(n);
  auto* xyz = static_cast<float*>(points->GetVoidPointer(0));
  vtkNew<vtkFloatArray> height;
  height->SetName(kHeightArray);
  height->SetNumberOfValues(n);
  for (vtkIdType i = 0; i < n; ++i) {
    const auto& p = cloud.points[indices[static_cast<std::size_t>(i)]];
    std::copy(p.data(), p.data() + 3, xyz + 3 * i);
    height->SetValue(i, up == UpAxis::PlusZ ? p.z() : -p.y());
  }
  poly->Initialize();
  poly->SetPoints(points);
  setVertices(poly, everyPointAVertex ? n : 0,
              [](vtkIdType* ids, vtkIdType count) { std::iota(ids, ids + count, vtkIdType{0}); });
  poly->GetPointData()->AddArray(height);
  if (cloud.hasColors()) {
    vtkNew<vtkUnsignedCharArray> rgb;
    rgb->SetName(kRgbArray);
    rgb->SetNumberOfComponents(3);
    rgb->SetNumberOfTuples(n);
    auto* out = rgb->GetPointer(0);
    for (vtkIdType i = 0; i < n; ++i) {
      const auto& c = cloud.colors[indices[static_cast<std::size_t>(i)]];
      out[3 * i] = c.r;
      out[3 * i + 1] = c.g;
      out[3 * i + 2] = c.b;
    }
    poly->GetPointData()->AddArray(rgb);
  }
}

}  // namespace

PointCloudLayer::PointCloudLayer(vtkRenderer* renderer) : renderer_(renderer) {
  fillPaletteTable(heightColors_, core::ScalarPalette::Viridis);  // the same map as every scalar colouring
  const std::array<std::tuple<vtkPolyData*, vtkPolyDataMapper*, vtkActor*>, 2> parts = {
      {{full_, fullMapper_, fullActor_}, {lod_, lodMapper_, lodActor_}}};
  for (const auto& [data, mapper, actor] : parts) {
    mapper->SetInputData(data);
    mapper->StaticOn();  // the data only changes through rebuild(), which calls Modified()
    actor->SetMapper(mapper);
    actor->GetProperty()->SetRepresentationToPoints();
    actor->GetProperty()->LightingOff();
    actor->GetProperty()->SetPointSize(2.0);
    actor->SetVisibility(0);
    actor->PickableOff();  // picking reads the depth buffer instead (see PointCloudView)
    renderer_->AddActor(actor);
  }
}

PointCloudLayer::~PointCloudLayer() {
  renderer_->RemoveActor(fullActor_);
  renderer_->RemoveActor(lodActor_);
}

void PointCloudLayer::setCloud(std::shared_ptr<const core::PointCloud> cloud) {
  cloud_ = std::move(cloud);
  rebuild();
}

std::size_t PointCloudLayer::shownPoints() const {
  return shownToCloud_.size();
}

std::size_t PointCloudLayer::drawnPoints() const {
  return static_cast<std::size_t>(full_->GetNumberOfVerts());
}

void PointCloudLayer::fitToView(const annotation::ScreenProjection& projection) {
  if (shownToCloud_.size() <= fitAbove_) {
    return;  // every point is a vertex
  }
  const bool lod = lowDetail_ && lod_->GetNumberOfPoints() > 0;
  vtkPolyData* poly = lod ? lod_.Get() : full_.Get();
  std::optional<FittedView>& fitted = lod ? lodFitted_ : fullFitted_;
  FittedView view{projection.worldToClip, projection.width, projection.height};
  if (fitted == view) {
    return;
  }
  const auto* xyz = static_cast<const float*>(poly->GetPoints()->GetVoidPointer(0));
  const std::vector<std::uint32_t> kept =
      nearestPerPixel(xyz, static_cast<std::size_t>(poly->GetNumberOfPoints()), projection);
  // The point arrays keep their times: the mapper uploads the new indices only.
  setVertices(poly, static_cast<vtkIdType>(kept.size()),
              [&kept](vtkIdType* ids, vtkIdType /*count*/) { std::copy(kept.begin(), kept.end(), ids); });
  fitted = std::move(view);
}

std::size_t PointCloudLayer::lodPoints() const {
  return std::min(lodBudget_, shownToCloud_.size());
}

void PointCloudLayer::refreshColors(const std::vector<std::uint32_t>& cloudIndices) {
  if (!cloud_ || !cloud_->hasColors()) {
    return;
  }
  const auto update = [&](vtkPolyData* poly, const std::vector<std::size_t>& toCloud) {
    auto* rgb = vtkUnsignedCharArray::SafeDownCast(poly->GetPointData()->GetArray(kRgbArray));
    if (rgb == nullptr || toCloud.empty()) {
      return;
    }
    unsigned char* out = rgb->GetPointer(0);
    bool changed = false;
    for (const std::uint32_t i : cloudIndices) {
      const auto it = std::lower_bound(toCloud.begin(), toCloud.end(), static_cast<std::size_t>(i));
      if (it == toCloud.end() || *it != i) {
        continue;
      }
      const auto k = static_cast<std::size_t>(it - toCloud.begin());
      const core::Rgb8& c = cloud_->colors[i];
      out[3 * k] = c.r;
      out[3 * k + 1] = c.g;
      out[3 * k + 2] = c.b;
      changed = true;
    }
    if (changed) {
      rgb->Modified();
      poly->Modified();
    }
  };
  update(full_, shownToCloud_);
  update(lod_, lodToCloud_);
}

void PointCloudLayer::rebuild() {
  shownToCloud_.clear();
  fullFitted_.reset();
  lodFitted_.reset();
  bounds_ = core::Bounds{};
  locator_ = nullptr;
  if (cloud_) {
    shownToCloud_.reserve(cloud_->size());
    for (std::size_t i = 0; i < cloud_->size(); ++i) {
      if (core::isFinitePoint(cloud_->points[i])) {
        shownToCloud_.push_back(i);
        bounds_.extend(cloud_->points[i]);
      }
    }
  }
  if (shownToCloud_.empty()) {
    full_->Initialize();
  } else {
    const bool fitted = shownToCloud_.size() > fitAbove_;  // fitToView chooses the vertices
    buildPolyData(*cloud_, shownToCloud_, upAxis_, !fitted, full_);
  }
  // The subset is built on the first moving frame (buildLod): a rebuild with a still camera (hide labelled, a new
  // cloud) costs only the full set.
  lod_->Initialize();
  lodToCloud_.clear();
  lodBuilt_ = false;
  full_->Modified();
  lod_->Modified();
  applyColoring();
  setLowDetail(lowDetail_);
}

ColorMode PointCloudLayer::effectiveColorMode() const {
  if (mode_ == ColorMode::Rgb && (!cloud_ || !cloud_->hasColors())) {
    return ColorMode::Height;
  }
  return mode_;
}

void PointCloudLayer::setColorMode(ColorMode mode) {
  mode_ = mode;
  applyColoring();
}

void PointCloudLayer::setUniformColor(const QColor& color) {
  uniform_ = color;
  applyColoring();
}

void PointCloudLayer::setUpAxis(UpAxis axis) {
  if (axis != upAxis_) {
    upAxis_ = axis;
    rebuild();
  }
}

void PointCloudLayer::applyColoring() {
  const ColorMode mode = effectiveColorMode();
  const double lo = upAxis_ == UpAxis::PlusZ ? bounds_.min.z() : -bounds_.max.y();
  const double hi = upAxis_ == UpAxis::PlusZ ? bounds_.max.z() : -bounds_.min.y();
  for (vtkPolyDataMapper* mapper : {fullMapper_.Get(), lodMapper_.Get()}) {
    if (mode == ColorMode::Uniform) {
      mapper->ScalarVisibilityOff();
      continue;
    }
    mapper->ScalarVisibilityOn();
    mapper->SetScalarModeToUsePointFieldData();
    if (mode == ColorMode::Rgb) {
      mapper->SelectColorArray(kRgbArray);
      mapper->SetColorModeToDirectScalars();
    } else {
      mapper->SelectColorArray(kHeightArray);
      mapper->SetColorModeToMapScalars();
      mapper->SetLookupTable(heightColors_);
      mapper->UseLookupTableScalarRangeOff();
      mapper->SetScalarRange(bounds_.empty() ? 0.0 : lo, bounds_.empty() || hi <= lo ? lo + 1.0 : hi);
    }
  }
  for (vtkActor* actor : {fullActor_.Get(), lodActor_.Get()}) {
    actor->GetProperty()->SetColor(uniform_.redF(), uniform_.greenF(), uniform_.blueF());
  }
}

void PointCloudLayer::setPointSize(double pixels) {
  fullActor_->GetProperty()->SetPointSize(static_cast<float>(pixels));
  lodActor_->GetProperty()->SetPointSize(static_cast<float>(pixels));
}

void PointCloudLayer::setLodBudget(std::size_t points) {
  lodBudget_ = std::max<std::size_t>(points, 1000);
  rebuild();
}

void PointCloudLayer::setNearestPerPixelAbove(std::size_t points) {
  if (points != fitAbove_) {
    fitAbove_ = points;
    rebuild();
  }
}

void PointCloudLayer::buildLod() {
  lodBuilt_ = true;
  lodFitted_.reset();
  if (shownToCloud_.size() <= lodBudget_) {
    return;  // the full set is drawn while moving too
  }
  // A fixed-seed random subset of exactly lodBudget_ points, uniform over the cloud and identical from run to run;
  // selection sampling keeps it in ascending order in one pass.
  std::vector<std::size_t> subset;
  subset.reserve(lodBudget_);
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const std::size_t total = shownToCloud_.size();
  for (std::size_t i = 0; i < total && subset.size() < lodBudget_; ++i) {
    const auto needed = static_cast<double>(lodBudget_ - subset.size());
    if (static_cast<double>(total - i) * unit(rng) < needed) {
      subset.push_back(shownToCloud_[i]);
    }
  }
  buildPolyData(*cloud_, subset, upAxis_, shownToCloud_.size() <= fitAbove_, lod_);
  lodToCloud_ = std::move(subset);
  lod_->Modified();
}

void PointCloudLayer::setLowDetail(bool low) {
  lowDetail_ = low;
  if (low && !lodBuilt_) {
    buildLod();
  }
  const bool haveData = !shownToCloud_.empty();
  const bool useLod = low && lod_->GetNumberOfPoints() > 0;
  fullActor_->SetVisibility(haveData && !useLod ? 1 : 0);
  lodActor_->SetVisibility(haveData && useLod ? 1 : 0);
}

std::optional<std::size_t> PointCloudLayer::nearestPoint(const Eigen::Vector3d& world, double maxDistance) const {
  if (shownToCloud_.empty()) {
    return std::nullopt;
  }
  if (!locator_) {
    // Over the points alone: fitToView's new vertices must not make the locator rebuild itself on the next pick.
    vtkNew<vtkPolyData> points;
    points->SetPoints(full_->GetPoints());
    locator_ = vtkSmartPointer<vtkStaticPointLocator>::New();
    locator_->SetDataSet(points);
    locator_->BuildLocator();
  }
  double distance2 = 0.0;
  const double query[3] = {world.x(), world.y(), world.z()};
  const vtkIdType id = locator_->FindClosestPointWithinRadius(maxDistance, query, distance2);
  if (id < 0) {
    return std::nullopt;
  }
  return shownToCloud_[static_cast<std::size_t>(id)];
}

}  // namespace pomeseg::widgets
