#include "widgets/view/point_cloud_view.h"

#include "widgets/view/offscreen_render_surface.h"
#include "widgets/view/point_cloud_layer.h"
#include "widgets/view/scene_overlay.h"

#include <QKeyEvent>
#include <QMouseEvent>
#include <QPainter>
#include <QPen>
#include <QPolygonF>
#include <QWheelEvent>

#include <Eigen/Eigenvalues>
#include <vtkActor.h>
#include <vtkAxesActor.h>
#include <vtkCallbackCommand.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCommand.h>
#include <vtkGenericRenderWindowInteractor.h>
#include <vtkInteractorStyleTrackballCamera.h>
#include <vtkMatrix4x4.h>
#include <vtkOrientationMarkerWidget.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>

#include <algorithm>
#include <cmath>
#include <tuple>

namespace pomeseg::widgets {
namespace {

constexpr int kDragThresholdPixels = 3;
const QColor kContextColor(84, 86, 92);  // the filtered-out context points: dim against the background gradient
constexpr int kWheelSettleMs = 250;

Eigen::Vector3d toEigen(const double* v) {
  return {v[0], v[1], v[2]};
}

}  // namespace

struct PointCloudView::VtkParts {
  vtkNew<vtkRenderer> renderer;
  vtkNew<vtkGenericRenderWindowInteractor> interactor;
  vtkNew<vtkInteractorStyleTrackballCamera> style;
  vtkNew<vtkAxesActor> axes;
  vtkNew<vtkOrientationMarkerWidget> axesWidget;
  vtkNew<vtkCallbackCommand> renderRequested;
  vtkNew<vtkPolyData> marker;
  vtkNew<vtkPolyDataMapper> markerMapper;
  vtkNew<vtkActor> markerActor;
};

PointCloudView::PointCloudView(QWidget* parent)
    : QWidget(parent), surface_(std::make_unique<OffscreenRenderSurface>()), vtk_(std::make_unique<VtkParts>()) {
  qRegisterMetaType<PickedPoint>();
  setAttribute(Qt::WA_OpaquePaintEvent);
  setAttribute(Qt::WA_NoSystemBackground);
  setFocusPolicy(Qt::StrongFocus);
  setMouseTracking(false);
  setMinimumSize(64, 64);
  setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Expanding);

  renderer_ = vtk_->renderer;
  vtkRenderWindow* window = surface_->window();
  window->AddRenderer(renderer_);
  renderer_->GradientBackgroundOn();
  renderer_->SetBackground(0.11, 0.12, 0.14);   // bottom
  renderer_->SetBackground2(0.24, 0.27, 0.31);  // top

  // The interactor never renders by itself: its render requests become a coalesced Qt update.
  vtk_->interactor->SetRenderWindow(window);
  vtk_->interactor->SetInteractorStyle(vtk_->style);
  vtk_->interactor->EnableRenderOff();
  vtk_->renderRequested->SetClientData(this);
  vtk_->renderRequested->SetCallback([](vtkObject*, unsigned long, void* self, void*) {
    auto* view = static_cast<PointCloudView*>(self);
    view->requestRender();
    emit view->cameraChanged();
  });
  vtk_->interactor->AddObserver(vtkCommand::RenderEvent, vtk_->renderRequested);
  vtk_->interactor->Initialize();
  vtk_->style->SetDefaultRenderer(renderer_);
  vtk_->style->AutoAdjustCameraClippingRangeOn();

  vtk_->axesWidget->SetOrientationMarker(vtk_->axes);
  vtk_->axesWidget->SetInteractor(vtk_->interactor);
  vtk_->axesWidget->SetViewport(0.0, 0.0, 0.16, 0.22);
  vtk_->axesWidget->SetEnabled(1);
  vtk_->axesWidget->InteractiveOff();

  layer_ = std::make_unique<PointCloudLayer>(renderer_);
  context_ = std::make_unique<PointCloudLayer>(renderer_);
  context_->setColorMode(ColorMode::Uniform);
  context_->setUniformColor(kContextColor);
  overlay_ = std::make_unique<OverlayLayer>(renderer_);
  armOverlay_ = std::make_unique<OverlayLayer>(renderer_);
  scalarBar_ = std::make_unique<ScalarBarLayer>(renderer_);
  layer_->setPointSize(pointSize_);

  // The picked-point marker: one large yellow point drawn over the cloud.
  vtk_->markerMapper->SetInputData(vtk_->marker);
  vtk_->markerActor->SetMapper(vtk_->markerMapper);
  vtk_->markerActor->GetProperty()->SetColor(1.0, 0.85, 0.0);
  vtk_->markerActor->GetProperty()->LightingOff();
  vtk_->markerActor->PickableOff();
  vtk_->markerActor->VisibilityOff();
  renderer_->AddActor(vtk_->markerActor);

  wheelSettle_.setSingleShot(true);
  wheelSettle_.setInterval(kWheelSettleMs);
  connect(&wheelSettle_, &QTimer::timeout, this, &PointCloudView::requestRender);
}

PointCloudView::~PointCloudView() {
  vtk_->axesWidget->SetEnabled(0);
  vtk_->interactor->RemoveObserver(vtk_->renderRequested);
  overlay_.reset();
  armOverlay_.reset();
  scalarBar_.reset();
  layer_.reset();
  context_.reset();
  vtk_.reset();
  surface_.reset();
}

void PointCloudView::setPickMarker(const std::optional<Eigen::Vector3f>& position) {
  if (position) {
    vtkNew<vtkPoints> points;
    points->InsertNextPoint(position->x(), position->y(), position->z());
    vtkNew<vtkCellArray> verts;
    const vtkIdType id = 0;
    verts->InsertNextCell(1, &id);
    vtk_->marker->SetPoints(points);
    vtk_->marker->SetVerts(verts);
    vtk_->marker->Modified();
  }
  vtk_->markerActor->SetVisibility(position ? 1 : 0);
  requestRender();
}

bool PointCloudView::pickMarkerVisible() const {
  return vtk_->markerActor->GetVisibility() != 0;
}

void PointCloudView::setCloud(std::shared_ptr<const core::PointCloud> cloud, UpAxis up) {
  setPickMarker(std::nullopt);
  upAxis_ = up;
  layer_->setUpAxis(up);
  layer_->setCloud(std::move(cloud));
  contextCloud_.reset();
  context_->setCloud(nullptr);
  resetCamera();
  cameraMovedByUser_ = false;
}

void PointCloudView::updateCloud(std::shared_ptr<const core::PointCloud> cloud) {
  layer_->setCloud(std::move(cloud));
  requestRender();
}

void PointCloudView::setOverlay(const SceneOverlay& overlay) {
  overlay_->set(overlay);
  requestRender();
}

const SceneOverlay& PointCloudView::overlay() const {
  return overlay_->current();
}

void PointCloudView::setStrokeMode(bool on) {
  strokeMode_ = on;
  setCursor(on ? Qt::CrossCursor : Qt::ArrowCursor);
}

annotation::ScreenProjection PointCloudView::screenProjection() const {
  const QSize pixels = renderPixelSize();
  annotation::ScreenProjection p;
  p.width = std::max(1, pixels.width());
  p.height = std::max(1, pixels.height());
  vtkMatrix4x4* m = renderer_->GetActiveCamera()->GetCompositeProjectionTransformMatrix(
      static_cast<double>(p.width) / p.height, -1.0, 1.0);
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) {
      p.worldToClip(r, c) = m->GetElement(r, c);
    }
  }
  return p;
}

annotation::DepthImage PointCloudView::depthImage() {
  if (dirty_ || lastFrameLowDetail_ || frame_.size() != renderPixelSize()) {
    renderFrame(false);
  }
  const QSize pixels = renderPixelSize();
  const int radius = std::max(pixels.width(), pixels.height());
  const auto patch = surface_->readDepth(0, 0, radius);
  annotation::DepthImage image;
  if (patch.x0 == 0 && patch.y0 == 0 && patch.width == pixels.width() && patch.height == pixels.height()) {
    image.width = patch.width;
    image.height = patch.height;
    image.depth = patch.depth;
  }
  return image;
}

void PointCloudView::refreshColors(const std::vector<std::uint32_t>& cloudIndices) {
  layer_->refreshColors(cloudIndices);
  requestRender();
}

void PointCloudView::setArmOverlay(const SceneOverlay& overlay) {
  armOverlay_->set(overlay);
  requestRender();
}

const SceneOverlay& PointCloudView::armOverlay() const {
  return armOverlay_->current();
}

std::shared_ptr<const core::PointCloud> PointCloudView::cloud() const {
  return layer_->cloud();
}

std::size_t PointCloudView::shownPoints() const {
  return layer_->shownPoints();
}

std::size_t PointCloudView::drawnPoints() const {
  return layer_->drawnPoints();
}

void PointCloudView::setColorMode(ColorMode mode) {
  const bool changed = mode != layer_->colorMode();
  layer_->setColorMode(mode);
  requestRender();
  if (changed) {
    emit colorModeChanged(mode);
  }
}

ColorMode PointCloudView::colorMode() const {
  return layer_->colorMode();
}

ColorMode PointCloudView::effectiveColorMode() const {
  return layer_->effectiveColorMode();
}

std::optional<std::pair<double, double>> PointCloudView::heightRange() const {
  const core::Bounds b = layer_->bounds();
  if (effectiveColorMode() != ColorMode::Height || b.empty() || !layer_->cloud()) {
    return std::nullopt;
  }
  return upAxis_ == UpAxis::PlusZ ? std::make_pair(static_cast<double>(b.min.z()), static_cast<double>(b.max.z()))
                                  : std::make_pair(static_cast<double>(-b.max.y()), static_cast<double>(-b.min.y()));
}

void PointCloudView::setUniformColor(const QColor& color) {
  layer_->setUniformColor(color);
  requestRender();
}

void PointCloudView::setUpAxis(UpAxis up) {
  if (up != upAxis_) {
    upAxis_ = up;
    layer_->setUpAxis(up);
    resetCamera();
  }
}

void PointCloudView::setPointSize(double size) {
  pointSize_ = std::clamp(size, 1.0, 20.0);
  requestRender();
}

void PointCloudView::setBackground(const QColor& top, const QColor& bottom) {
  renderer_->SetBackground(bottom.redF(), bottom.greenF(), bottom.blueF());
  renderer_->SetBackground2(top.redF(), top.greenF(), top.blueF());
  renderer_->SetGradientBackground(top != bottom);
  requestRender();
}

void PointCloudView::setScalarBar(const std::optional<ScalarBarSpec>& spec) {
  if (spec == externalBar_) {
    return;
  }
  externalBar_ = spec;
  requestRender();
}

const std::optional<ScalarBarSpec>& PointCloudView::scalarBar() const {
  return scalarBar_->spec();
}

void PointCloudView::setSurfacesVisible(bool visible) {
  overlay_->setMeshesVisible(visible);
  requestRender();
}

bool PointCloudView::surfacesVisible() const {
  return overlay_->meshesVisible();
}

void PointCloudView::setLabelsVisible(bool visible) {
  labelsVisible_ = visible;
  requestRender();
}

void PointCloudView::setContext(std::shared_ptr<const core::PointCloud> context) {
  contextCloud_ = std::move(context);
  context_->setCloud(contextVisible_ ? contextCloud_ : nullptr);
  requestRender();
}

std::shared_ptr<const core::PointCloud> PointCloudView::context() const {
  return contextCloud_;
}

void PointCloudView::setContextVisible(bool visible) {
  contextVisible_ = visible;
  context_->setCloud(visible ? contextCloud_ : nullptr);
  requestRender();
}

void PointCloudView::setOrientationAxesVisible(bool visible) {
  vtk_->axesWidget->SetEnabled(visible ? 1 : 0);
  if (visible) {
    vtk_->axesWidget->InteractiveOff();
  }
  requestRender();
}

void PointCloudView::setLevelOfDetailBudget(std::size_t points) {
  layer_->setLodBudget(points);
  context_->setLodBudget(points);
}

void PointCloudView::setNearestPerPixelAbove(std::size_t points) {
  layer_->setNearestPerPixelAbove(points);
  context_->setNearestPerPixelAbove(points);
  requestRender();
}

std::size_t PointCloudView::levelOfDetailBudget() const {
  return layer_->lodBudget();
}

void PointCloudView::resetCamera() {
  vtkCamera* camera = renderer_->GetActiveCamera();
  const core::Bounds b = layer_->bounds();
  const Eigen::Vector3d centre = b.empty() ? Eigen::Vector3d::Zero().eval() : b.centre().cast<double>().eval();
  const Eigen::Vector3d direction = defaultViewDirection();
  const Eigen::Vector3d up = upVector();
  camera->SetFocalPoint(centre.data());
  const Eigen::Vector3d position = centre - direction;
  camera->SetPosition(position.data());
  camera->SetViewUp(up.data());
  camera->SetViewAngle(30.0);
  if (!b.empty()) {
    frameBounds(b);
    return;
  }
  renderer_->ResetCamera(-1, 1, -1, 1, -1, 1);
  renderer_->ResetCameraClippingRange();
  requestRender();
  emit cameraChanged();
}

Eigen::Vector3d PointCloudView::defaultViewDirection() const {
  // Base frame: from behind the robot towards the scene (+x, the arm's forward), slightly from above; camera frame:
  // along +z, as the sensor saw it.
  return upAxis_ == UpAxis::PlusZ ? Eigen::Vector3d(1.0, 0.0, -0.3).normalized() : Eigen::Vector3d(0.0, 0.0, 1.0);
}

Eigen::Vector3d PointCloudView::upVector() const {
  return upAxis_ == UpAxis::PlusZ ? Eigen::Vector3d(0.0, 0.0, 1.0) : Eigen::Vector3d(0.0, -1.0, 0.0);
}

void PointCloudView::facePrincipalPlane() {
  const auto cloud = layer_->cloud();
  const core::Bounds b = layer_->bounds();
  if (!cloud || b.empty()) {
    return;
  }
  // Mean and covariance over at most ~20 000 finite points (strided).
  const std::size_t stride = std::max<std::size_t>(1, cloud->size() / 20000);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  double n = 0.0;
  for (std::size_t i = 0; i < cloud->size(); i += stride) {
    const Eigen::Vector3d p = cloud->points[i].cast<double>();
    if (p.allFinite()) {
      mean += p;
      second += p * p.transpose();
      n += 1.0;
    }
  }
  if (n < 3.0) {
    return;
  }
  mean /= n;
  const Eigen::Matrix3d covariance = second / n - mean * mean.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
  const Eigen::Vector3d spread = solver.eigenvalues();  // ascending
  if (solver.info() != Eigen::Success || !(spread[0] < 0.5 * spread[1])) {
    return;  // no clear plane (a ball, a line): resetCamera's view stands
  }
  Eigen::Vector3d towardsCamera = solver.eigenvectors().col(0);
  const double originSide = (-mean).dot(towardsCamera);
  const Eigen::Vector3d up = upVector();
  if (std::abs(originSide) > 1e-6 * std::max(1.0, mean.norm())) {
    towardsCamera *= originSide < 0.0 ? -1.0 : 1.0;
  } else if (towardsCamera.dot(defaultViewDirection()) > 0.0) {
    towardsCamera = -towardsCamera;  // a plane through the origin: from resetCamera's side
  }
  Eigen::Vector3d viewUp = up - up.dot(towardsCamera) * towardsCamera;
  if (viewUp.norm() < 1e-3) {
    viewUp = solver.eigenvectors().col(2);  // looking along the up axis: the widest axis is up
  }
  vtkCamera* camera = renderer_->GetActiveCamera();
  camera->SetFocalPoint(mean.data());
  const Eigen::Vector3d position = mean + towardsCamera;
  camera->SetPosition(position.data());
  const Eigen::Vector3d upNormalised = viewUp.normalized();
  camera->SetViewUp(upNormalised.data());
  frameBounds(b);
}

void PointCloudView::frameBounds(const core::Bounds& box) {
  if (box.empty()) {
    return;
  }
  renderer_->ResetCamera(box.min.x(), box.max.x(), box.min.y(), box.max.y(), box.min.z(), box.max.z());
  fitBoxInView(box);
  renderer_->ResetCameraClippingRange();
  requestRender();
  emit cameraChanged();
}

void PointCloudView::fitBoxInView(const core::Bounds& box) {
  // VTK fits the bounding sphere, which leaves flat or elongated clouds small. Dolly until the
  // box's projected corners fill kFitFraction of the tighter view axis (a few fixed-point steps:
  // under perspective the near corners grow faster than the far ones).
  constexpr double kFitFraction = 0.85;
  const QSize pixels = renderPixelSize();
  surface_->window()->SetSize(pixels.width(), pixels.height());
  vtkCamera* camera = renderer_->GetActiveCamera();
  for (int iteration = 0; iteration < 4; ++iteration) {
    double extent = 0.0;
    for (int corner = 0; corner < 8; ++corner) {
      renderer_->SetWorldPoint((corner & 1) != 0 ? box.max.x() : box.min.x(),
                               (corner & 2) != 0 ? box.max.y() : box.min.y(),
                               (corner & 4) != 0 ? box.max.z() : box.min.z(), 1.0);
      renderer_->WorldToView();
      const double* v = renderer_->GetViewPoint();
      extent = std::max({extent, std::abs(v[0]), std::abs(v[1])});
    }
    if (extent <= 0.0 || !std::isfinite(extent) || std::abs(extent - kFitFraction) < 0.01) {
      break;
    }
    camera->Dolly(std::clamp(kFitFraction / extent, 0.25, 4.0));
    renderer_->ResetCameraClippingRange();
  }
}

void PointCloudView::rotateCamera(double azimuthDegrees, double elevationDegrees) {
  vtkCamera* camera = renderer_->GetActiveCamera();
  camera->Azimuth(azimuthDegrees);
  camera->Elevation(elevationDegrees);
  camera->OrthogonalizeViewUp();
  renderer_->ResetCameraClippingRange();
  requestRender();
  emit cameraChanged();
}

void PointCloudView::zoomCamera(double factor) {
  if (factor > 0.0) {
    renderer_->GetActiveCamera()->Dolly(factor);
    renderer_->ResetCameraClippingRange();
    requestRender();
    emit cameraChanged();
  }
}

CameraPose PointCloudView::cameraPose() const {
  vtkCamera* camera = renderer_->GetActiveCamera();
  return {toEigen(camera->GetPosition()), toEigen(camera->GetFocalPoint()), toEigen(camera->GetViewUp())};
}

void PointCloudView::setCameraPose(const CameraPose& pose) {
  vtkCamera* camera = renderer_->GetActiveCamera();
  camera->SetPosition(pose.position.data());
  camera->SetFocalPoint(pose.focalPoint.data());
  camera->SetViewUp(pose.viewUp.data());
  camera->OrthogonalizeViewUp();
  renderer_->ResetCameraClippingRange();
  requestRender();
  emit cameraChanged();
}

QSize PointCloudView::renderPixelSize() const {
  const double ratio = devicePixelRatioF();
  return {std::max(1, static_cast<int>(std::lround(width() * ratio))),
          std::max(1, static_cast<int>(std::lround(height() * ratio)))};
}

void PointCloudView::requestRender() {
  dirty_ = true;
  update();
}

bool PointCloudView::wantLowDetail() const {
  return dragging_ || wheelSettle_.isActive();
}

void PointCloudView::renderFrame(bool lowDetail) {
  QElapsedTimer timer;
  timer.start();
  const QSize pixels = renderPixelSize();
  surface_->setPixelSize(pixels);
  vtk_->interactor->SetSize(pixels.width(), pixels.height());
  layer_->setPointSize(pointSize_ * devicePixelRatioF());
  vtk_->markerActor->GetProperty()->SetPointSize(static_cast<float>((pointSize_ + 8.0) * devicePixelRatioF()));
  layer_->setLowDetail(lowDetail);
  context_->setPointSize(std::max(1.0, 0.5 * pointSize_ * devicePixelRatioF()));
  context_->setLowDetail(lowDetail);
  const annotation::ScreenProjection projection = screenProjection();
  layer_->fitToView(projection);
  context_->fitToView(projection);
  // The bar of what the points are coloured by: the height while colouring by height, otherwise whatever the owner of
  // the shown colours set (entropy, the surfaces' spread).
  if (const auto range = heightRange()) {
    scalarBar_->set(ScalarBarSpec{tr("height (m)"), range->first, range->second, core::ScalarPalette::Viridis});
  } else {
    scalarBar_->set(externalBar_);
  }
  renderer_->ResetCameraClippingRange();
  frame_ = surface_->render();
  frame_.setDevicePixelRatio(devicePixelRatioF());
  if (labelsVisible_ && !overlay_->current().labels.empty()) {
    drawLabels(frame_);
  }
  dirty_ = false;
  lastFrameLowDetail_ = lowDetail && layer_->lowDetail() && layer_->lodPoints() < layer_->shownPoints();
  lastFrameMs_ = static_cast<double>(timer.nsecsElapsed()) / 1e6;
  emit frameRendered(lastFrameMs_, lastFrameLowDetail_);
}

QImage PointCloudView::renderImage() {
  renderFrame(false);
  return frame_;
}

void PointCloudView::paintEvent(QPaintEvent* /*event*/) {
  const bool low = wantLowDetail();
  if (dirty_ || frame_.size() != renderPixelSize() || (lastFrameLowDetail_ && !low)) {
    renderFrame(low);
  }
  QPainter painter(this);
  painter.drawImage(QPointF(0.0, 0.0), frame_);
  if (strokeOutline_ && !strokeOutline_->path.empty()) {
    drawStrokeOutline(painter);
  }
}

void PointCloudView::drawLabels(QImage& frame) const {
  const annotation::ScreenProjection projection = screenProjection();
  QPainter painter(&frame);
  painter.setRenderHint(QPainter::Antialiasing);
  painter.setRenderHint(QPainter::TextAntialiasing);
  QFont font = painter.font();
  font.setBold(true);
  painter.setFont(font);  // the frame's device pixel ratio scales the logical font and coordinates
  const double toLogical = 1.0 / frame.devicePixelRatio();
  const QFontMetrics metrics(font);
  for (const SceneOverlay::Label& label : overlay_->current().labels) {
    const auto at = projection.pixel(label.position.cast<double>());
    if (!at) {
      continue;  // behind the camera
    }
    const double x = at->x() * toLogical;
    const double y = at->y() * toLogical;
    const QString text = QString::fromStdString(label.text);
    const double textWidth = metrics.horizontalAdvance(text);
    const QRectF box(x - textWidth / 2.0 - 4.0, y - metrics.height() - 4.0, textWidth + 8.0, metrics.height() + 2.0);
    painter.setPen(Qt::NoPen);
    painter.setBrush(QColor(20, 20, 20, 185));
    painter.drawRoundedRect(box, 3.0, 3.0);
    painter.setPen(QColor(label.color.r, label.color.g, label.color.b));
    painter.drawText(box, Qt::AlignCenter, text);
  }
}

void PointCloudView::setStrokeOutline(std::optional<annotation::SelectionShape> outline) {
  strokeOutline_ = std::move(outline);
  update();
}

void PointCloudView::drawStrokeOutline(QPainter& painter) const {
  const annotation::SelectionShape& s = *strokeOutline_;
  const double toLogical = 1.0 / devicePixelRatioF();
  const auto at = [&](const Eigen::Vector2f& p) { return QPointF(p.x() * toLogical, p.y() * toLogical); };
  painter.setRenderHint(QPainter::Antialiasing);
  painter.setBrush(Qt::NoBrush);
  // A dark halo under a white dashed line: visible over bright and dark points alike.
  for (const auto& [color, width, style] : {std::tuple{QColor(0, 0, 0, 160), 3.0, Qt::SolidLine},
                                            std::tuple{QColor(255, 255, 255, 235), 1.5, Qt::DashLine}}) {
    painter.setPen(QPen(color, width, style));
    switch (s.kind) {
      case annotation::SelectionShape::Kind::Brush: {
        const double r = s.radius * toLogical;
        painter.drawEllipse(at(s.path.back()), r, r);
        break;
      }
      case annotation::SelectionShape::Kind::Box:
        painter.drawRect(QRectF(at(s.path.front()), at(s.path.back())).normalized());
        break;
      case annotation::SelectionShape::Kind::Lasso: {
        QPolygonF polygon;
        for (const auto& p : s.path) {
          polygon << at(p);
        }
        painter.drawPolygon(polygon);  // closed: what the release would select
        break;
      }
    }
  }
}

void PointCloudView::resizeEvent(QResizeEvent* event) {
  QWidget::resizeEvent(event);
  requestRender();
}

QPoint PointCloudView::toVtk(QPointF widgetPosition) const {
  const double ratio = devicePixelRatioF();
  return {static_cast<int>(std::lround(widgetPosition.x() * ratio)),
          static_cast<int>(std::lround(widgetPosition.y() * ratio))};
}

void PointCloudView::forwardMouse(QMouseEvent* event, unsigned long vtkEvent) {
  const QPoint p = toVtk(event->position());
  const QSize pixels = renderPixelSize();
  vtk_->interactor->SetSize(pixels.width(), pixels.height());
  const auto modifiers = event->modifiers();
  vtk_->interactor->SetEventInformationFlipY(p.x(), p.y(), (modifiers & Qt::ControlModifier) ? 1 : 0,
                                             (modifiers & Qt::ShiftModifier) ? 1 : 0);
  vtk_->interactor->SetAltKey((modifiers & Qt::AltModifier) ? 1 : 0);
  vtk_->interactor->InvokeEvent(vtkEvent, nullptr);
}

void PointCloudView::mousePressEvent(QMouseEvent* event) {
  if (pressedButton_ != Qt::NoButton) {
    return;  // one button at a time, like VTK's styles
  }
  pressedButton_ = event->button();
  pressPosition_ = event->position();
  dragging_ = false;
  if (strokeMode_ && event->button() == Qt::LeftButton) {
    stroking_ = true;
    dragging_ = true;  // reduced detail while painting
    const double ratio = devicePixelRatioF();
    emit stroke(0, event->position() * ratio, event->modifiers());
    event->accept();
    return;
  }
  cameraMovedByUser_ = true;  // every other press drives the camera (trackball, pan, zoom)
  switch (event->button()) {
    case Qt::LeftButton:
      forwardMouse(event, vtkCommand::LeftButtonPressEvent);
      break;
    case Qt::MiddleButton:
      forwardMouse(event, vtkCommand::MiddleButtonPressEvent);
      break;
    case Qt::RightButton:
      forwardMouse(event, vtkCommand::RightButtonPressEvent);
      break;
    default:
      pressedButton_ = Qt::NoButton;
      break;
  }
  event->accept();
}

void PointCloudView::mouseMoveEvent(QMouseEvent* event) {
  if (pressedButton_ == Qt::NoButton) {
    return;
  }
  if (stroking_) {
    emit stroke(1, event->position() * devicePixelRatioF(), event->modifiers());
    event->accept();
    return;
  }
  if (!dragging_ && (event->position() - pressPosition_).manhattanLength() >= kDragThresholdPixels) {
    dragging_ = true;
  }
  forwardMouse(event, vtkCommand::MouseMoveEvent);
  event->accept();
}

void PointCloudView::mouseReleaseEvent(QMouseEvent* event) {
  if (event->button() != pressedButton_) {
    return;
  }
  if (stroking_) {
    stroking_ = false;
    pressedButton_ = Qt::NoButton;
    dragging_ = false;
    emit stroke(2, event->position() * devicePixelRatioF(), event->modifiers());
    requestRender();  // back to full detail
    event->accept();
    return;
  }
  switch (event->button()) {
    case Qt::LeftButton:
      forwardMouse(event, vtkCommand::LeftButtonReleaseEvent);
      break;
    case Qt::MiddleButton:
      forwardMouse(event, vtkCommand::MiddleButtonReleaseEvent);
      break;
    case Qt::RightButton:
      forwardMouse(event, vtkCommand::RightButtonReleaseEvent);
      break;
    default:
      break;
  }
  const bool wasClick = !dragging_ && event->button() == Qt::LeftButton;
  pressedButton_ = Qt::NoButton;
  dragging_ = false;
  requestRender();  // back to full detail
  if (wasClick) {
    if (const auto picked = pickAt(event->position().toPoint())) {
      setPickMarker(picked->position);
      emit pointPicked(*picked);
    } else {
      setPickMarker(std::nullopt);
      emit pickMissed(event->position().toPoint());
    }
  }
  event->accept();
}

void PointCloudView::mouseDoubleClickEvent(QMouseEvent* event) {
  if (event->button() == Qt::LeftButton) {
    if (const auto picked = pickAt(event->position().toPoint())) {
      centreRotationOn(picked->position);
    }
  }
  event->accept();
}

void PointCloudView::centreRotationOn(const Eigen::Vector3f& point) {
  vtkCamera* camera = renderer_->GetActiveCamera();
  const Eigen::Vector3d focal = toEigen(camera->GetFocalPoint());
  const Eigen::Vector3d shift = point.cast<double>() - focal;
  const Eigen::Vector3d position = toEigen(camera->GetPosition()) + shift;
  const Eigen::Vector3d target = focal + shift;
  camera->SetFocalPoint(target.data());
  camera->SetPosition(position.data());
  renderer_->ResetCameraClippingRange();
  requestRender();
  emit cameraChanged();
}

void PointCloudView::wheelEvent(QWheelEvent* event) {
  const int steps = event->angleDelta().y() / 120;
  const int direction = steps != 0 ? steps : (event->angleDelta().y() > 0 ? 1 : event->angleDelta().y() < 0 ? -1 : 0);
  if (direction == 0) {
    event->ignore();
    return;
  }
  wheelSettle_.start();
  cameraMovedByUser_ = true;
  const QPoint p = toVtk(event->position());
  const QSize pixels = renderPixelSize();
  vtk_->interactor->SetSize(pixels.width(), pixels.height());
  vtk_->interactor->SetEventInformationFlipY(p.x(), p.y(), 0, 0);
  for (int i = 0; i < std::abs(direction); ++i) {
    vtk_->interactor->InvokeEvent(
        direction > 0 ? vtkCommand::MouseWheelForwardEvent : vtkCommand::MouseWheelBackwardEvent, nullptr);
  }
  event->accept();
}

namespace {

/// A key the view handles itself (with focus), with its help text.
struct ViewKey {
  std::vector<int> keys;
  const char* input;
  const char* action;
  void (*apply)(PointCloudView& view);
};

constexpr double kStepDegrees = 10.0;

/// The view's keys: keyPressEvent and bindings() both read this table.
const std::vector<ViewKey>& viewKeys() {
  static const std::vector<ViewKey> keys{
      {{Qt::Key_R}, QT_TR_NOOP("R"), QT_TR_NOOP("reset the camera"), [](PointCloudView& v) { v.resetCamera(); }},
      {{Qt::Key_Plus, Qt::Key_Equal},
       QT_TR_NOOP("+"),
       QT_TR_NOOP("bigger points"),
       [](PointCloudView& v) { v.setPointSize(v.pointSize() + 1.0); }},
      {{Qt::Key_Minus},
       QT_TR_NOOP("-"),
       QT_TR_NOOP("smaller points"),
       [](PointCloudView& v) { v.setPointSize(v.pointSize() - 1.0); }},
      {{Qt::Key_Left},
       QT_TR_NOOP("Left"),
       QT_TR_NOOP("rotate 10° left"),
       [](PointCloudView& v) { v.rotateCamera(-kStepDegrees, 0.0); }},
      {{Qt::Key_Right},
       QT_TR_NOOP("Right"),
       QT_TR_NOOP("rotate 10° right"),
       [](PointCloudView& v) { v.rotateCamera(kStepDegrees, 0.0); }},
      {{Qt::Key_Up},
       QT_TR_NOOP("Up"),
       QT_TR_NOOP("rotate 10° up"),
       [](PointCloudView& v) { v.rotateCamera(0.0, kStepDegrees); }},
      {{Qt::Key_Down},
       QT_TR_NOOP("Down"),
       QT_TR_NOOP("rotate 10° down"),
       [](PointCloudView& v) { v.rotateCamera(0.0, -kStepDegrees); }},
      {{Qt::Key_PageUp}, QT_TR_NOOP("PgUp"), QT_TR_NOOP("zoom in"), [](PointCloudView& v) { v.zoomCamera(1.25); }},
      {{Qt::Key_PageDown}, QT_TR_NOOP("PgDown"), QT_TR_NOOP("zoom out"), [](PointCloudView& v) { v.zoomCamera(0.8); }},
  };
  return keys;
}

}  // namespace

std::vector<Binding> PointCloudView::bindings() {
  std::vector<Binding> out{
      {tr("Left drag"), tr("rotate (trackball)")},
      {tr("Shift + left drag, middle drag"), tr("pan")},
      {tr("Right drag, wheel"), tr("zoom")},
      {tr("Ctrl + left drag"), tr("spin about the view axis")},
      {tr("Click"), tr("pick a point: index, coordinates and colour in the status bar and the log")},
      {tr("Double click"), tr("rotate about the picked point from now on")},
      {tr("Left drag / click, annotating"), tr("label with the current tool; Ctrl erases, Shift goes through")},
  };
  for (const ViewKey& key : viewKeys()) {
    out.push_back({tr(key.input), tr(key.action)});
  }
  return out;
}

void PointCloudView::keyPressEvent(QKeyEvent* event) {
  for (const ViewKey& key : viewKeys()) {
    if (std::find(key.keys.begin(), key.keys.end(), event->key()) != key.keys.end()) {
      cameraMovedByUser_ = true;
      key.apply(*this);
      event->accept();
      return;
    }
  }
  QWidget::keyPressEvent(event);
}

std::optional<PickedPoint> PointCloudView::pickAt(QPoint widgetPosition) {
  const auto cloud = layer_->cloud();
  if (!cloud || layer_->shownPoints() == 0) {
    return std::nullopt;
  }
  if (dirty_ || lastFrameLowDetail_ || frame_.size() != renderPixelSize()) {
    renderFrame(false);  // the depth buffer must hold the full-detail frame at this size
  }
  const QPoint p = toVtk(widgetPosition);
  const int vtkY = renderPixelSize().height() - 1 - p.y();
  const double sizePixels = pointSize_ * devicePixelRatioF();
  const int radius = std::max(3, static_cast<int>(std::ceil(sizePixels * 2.0)));
  const auto patch = surface_->readDepth(p.x(), vtkY, radius);

  // The hit: of the drawn pixels nearest to the cursor, the one nearest to the camera.
  double bestScore = std::numeric_limits<double>::infinity();
  int bestX = -1;
  int bestY = -1;
  float bestDepth = 1.0F;
  for (int row = 0; row < patch.height; ++row) {
    for (int col = 0; col < patch.width; ++col) {
      const float depth = patch.depth[static_cast<std::size_t>(row) * patch.width + col];
      if (depth >= 1.0F) {
        continue;
      }
      const double dx = patch.x0 + col - p.x();
      const double dy = patch.y0 + row - vtkY;
      const double score = dx * dx + dy * dy + depth;  // depth in [0, 1) breaks ties
      if (score < bestScore) {
        bestScore = score;
        bestX = patch.x0 + col;
        bestY = patch.y0 + row;
        bestDepth = depth;
      }
    }
  }
  if (bestX < 0) {
    return std::nullopt;
  }
  renderer_->SetDisplayPoint(bestX, bestY, bestDepth);
  renderer_->DisplayToWorld();
  const double* w = renderer_->GetWorldPoint();
  if (w[3] == 0.0) {
    return std::nullopt;
  }
  const Eigen::Vector3d world(w[0] / w[3], w[1] / w[3], w[2] / w[3]);

  // Tolerance: the world size of a few pixels at the hit's distance.
  vtkCamera* camera = renderer_->GetActiveCamera();
  const double distance = (world - toEigen(camera->GetPosition())).norm();
  const double pixelWorld =
      2.0 * distance * std::tan(camera->GetViewAngle() * M_PI / 360.0) / std::max(1, renderPixelSize().height());
  const auto index = layer_->nearestPoint(world, pixelWorld * (sizePixels + 3.0));
  if (!index) {
    return std::nullopt;
  }
  PickedPoint picked;
  picked.index = *index;
  picked.position = cloud->points[*index];
  if (cloud->hasColors()) {
    picked.color = cloud->colors[*index];
  }
  picked.widgetPosition = widgetPosition;
  return picked;
}

}  // namespace pomeseg::widgets
