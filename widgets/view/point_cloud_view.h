/// @brief PointCloudView: the interactive 3D view (VTK rendered offscreen, painted by a Qt6 widget).
#pragma once

#include "engine/annotation/screen_selection.h"
#include "engine/core/point_cloud.h"
#include "widgets/view/color_mode.h"
#include "widgets/view/scalar_bar_layer.h"

#include <QElapsedTimer>
#include <QImage>
#include <QTimer>
#include <QWidget>

#include <Eigen/Core>

#include <memory>
#include <optional>

class vtkRenderer;
class vtkGenericRenderWindowInteractor;
class vtkInteractorStyleTrackballCamera;
class vtkOrientationMarkerWidget;
class vtkCallbackCommand;

namespace pomeseg::widgets {

class OffscreenRenderSurface;
class OverlayLayer;
class PointCloudLayer;
struct SceneOverlay;

/// A point picked in the view: the cloud's point nearest to the visible surface under the cursor.
struct PickedPoint {
  std::size_t index = 0;  ///< into the shown cloud's points
  Eigen::Vector3f position{Eigen::Vector3f::Zero()};
  std::optional<core::Rgb8> color;
  QPoint widgetPosition;
};

/// Camera pose in world coordinates.
struct CameraPose {
  Eigen::Vector3d position{Eigen::Vector3d::Zero()};
  Eigen::Vector3d focalPoint{Eigen::Vector3d::Zero()};
  Eigen::Vector3d viewUp{Eigen::Vector3d::UnitZ()};
};

/// One input binding as the help lists it: the keys or mouse gesture, and what it does.
struct Binding {
  QString input;
  QString action;
};

/// The 3D view used across pomeseg.
///
/// Mouse: left drag rotates (trackball), Shift+left or middle drag pans, right drag or wheel zooms,
/// Ctrl+left drag spins; a left click picks a point, a double click also centres the rotation on it.
/// Keys (with focus): R reset camera, +/- point size, arrows rotate, Page Up/Down zoom.
/// While the camera moves, clouds above the level-of-detail budget draw a random subset.
///
/// Rendering: VTK renders into its own offscreen GLX window (Debian's VTK has no Qt6 module);
/// each frame is read back and painted. Renders are coalesced: many requests, one paint.
///
/// Threading: GUI thread only. Every VTK object the view owns is created, used and destroyed on
/// the GUI thread; clouds arrive as shared_ptr<const PointCloud> and are never mutated.
class PointCloudView : public QWidget {
  Q_OBJECT

 public:
  explicit PointCloudView(QWidget* parent = nullptr);
  ~PointCloudView() override;

  /// Shows `cloud` (nullptr clears) and resets the camera for `up`.
  void setCloud(std::shared_ptr<const core::PointCloud> cloud, UpAxis up = UpAxis::PlusZ);
  /// Replaces the shown cloud and keeps the camera where it is (live updates during a scan).
  void updateCloud(std::shared_ptr<const core::PointCloud> cloud);
  /// Geometry drawn over the cloud (frustums, candidates, the arm, a trajectory, apple surfaces).
  void setOverlay(const SceneOverlay& overlay);
  [[nodiscard]] const SceneOverlay& overlay() const;
  /// A second, small overlay that changes many times a second (the moving arm, a preview's ghost
  /// and its path) without rebuilding the main one.
  void setArmOverlay(const SceneOverlay& overlay);
  [[nodiscard]] const SceneOverlay& armOverlay() const;

  /// Stroke mode (annotation): the left button no longer rotates; its press, drags and release
  /// are reported as stroke() in device pixels (y down). Middle and right buttons still move
  /// the camera. While a stroke runs, frames are drawn at reduced detail.
  void setStrokeMode(bool on);
  [[nodiscard]] bool strokeMode() const { return strokeMode_; }
  /// The current camera as world → clip coordinates over the render's device pixels.
  [[nodiscard]] annotation::ScreenProjection screenProjection() const;
  /// The depth buffer of a full-detail frame of the current view (renders one if needed).
  [[nodiscard]] annotation::DepthImage depthImage();
  /// The shown cloud's colours of `cloudIndices` changed (the cloud object was edited in place
  /// by its owner): updates just those points.
  void refreshColors(const std::vector<std::uint32_t>& cloudIndices);
  [[nodiscard]] std::shared_ptr<const core::PointCloud> cloud() const;
  [[nodiscard]] std::size_t shownPoints() const;
  /// Points the full-detail frame draws: a cloud above setNearestPerPixelAbove draws each pixel's nearest only.
  [[nodiscard]] std::size_t drawnPoints() const;

  void setColorMode(ColorMode mode);
  [[nodiscard]] ColorMode colorMode() const;
  [[nodiscard]] ColorMode effectiveColorMode() const;
  /// The height colouring's range (m, along the up axis) when points are coloured by height.
  [[nodiscard]] std::optional<std::pair<double, double>> heightRange() const;
  void setUniformColor(const QColor& color);
  void setUpAxis(UpAxis up);
  [[nodiscard]] UpAxis upAxis() const { return upAxis_; }
  /// Point size in logical pixels (scaled by the device pixel ratio when drawn), 1..20.
  void setPointSize(double size);
  [[nodiscard]] double pointSize() const { return pointSize_; }
  void setBackground(const QColor& top, const QColor& bottom);
  void setOrientationAxesVisible(bool visible);
  /// Draws or hides the overlay's apple surfaces (translucent when drawn), so the points under them show.
  void setSurfacesVisible(bool visible);
  [[nodiscard]] bool surfacesVisible() const;
  /// Draws or hides the overlay's labels (the apples' ids), painted over the frame so leaves in front of an apple do
  /// not hide its id.
  void setLabelsVisible(bool visible);
  [[nodiscard]] bool labelsVisible() const { return labelsVisible_; }
  /// Context drawn dim grey with smaller points behind the shown cloud: the scan's points the colour filter removed,
  /// so the apples sit in their scene. Not framed, picked or counted; setCloud clears it, updateCloud keeps it.
  void setContext(std::shared_ptr<const core::PointCloud> context);
  [[nodiscard]] std::shared_ptr<const core::PointCloud> context() const;
  void setContextVisible(bool visible);
  [[nodiscard]] bool contextVisible() const { return contextVisible_; }
  /// The colour bar drawn in the view, at its right edge (nullopt: none), for colours its owner set (the Scan dock's
  /// entropy, the apple surfaces' spread). While the view colours by height it draws the height's bar instead.
  void setScalarBar(const std::optional<ScalarBarSpec>& spec);
  /// The bar the last frame drew (nullopt: none).
  [[nodiscard]] const std::optional<ScalarBarSpec>& scalarBar() const;

  /// Points drawn while the camera moves (clouds at most this big always draw in full).
  void setLevelOfDetailBudget(std::size_t points);
  [[nodiscard]] std::size_t levelOfDetailBudget() const;
  /// Clouds of more points (default 50k) draw only the point nearest the camera in each pixel: the same frame at a
  /// fraction of llvmpipe's cost. SIZE_MAX draws every point (the reference the tests and benchmarks compare with).
  void setNearestPerPixelAbove(std::size_t points);

  void resetCamera();
  /// The labelling tool's outline drawn over the view while a stroke lasts (path in device pixels, as the stroke
  /// signal gives them): the brush's circle at the cursor, the box, the lasso so far. nullopt: none.
  void setStrokeOutline(std::optional<annotation::SelectionShape> outline);
  [[nodiscard]] const std::optional<annotation::SelectionShape>& strokeOutline() const { return strokeOutline_; }
  /// Turns the camera to face the cloud's principal plane (the normal of its two widest principal axes), from the
  /// side of the origin, where a sensor-frame cloud's sensor is; a cloud without a clear plane keeps resetCamera's
  /// view. A file opens this way: a patch of fruit skin faces the camera instead of showing its edge.
  void facePrincipalPlane();
  /// Fits `box` in the view, keeping the viewing direction (a growing scan's map, arm, frustums and target).
  void frameBounds(const core::Bounds& box);
  /// Whether the user moved the camera (drag, wheel, keys) since the last cloud was set or forgetCameraMoves: then
  /// programmatic framing leaves the camera alone.
  [[nodiscard]] bool cameraMovedByUser() const { return cameraMovedByUser_; }
  void forgetCameraMoves() { cameraMovedByUser_ = false; }
  void rotateCamera(double azimuthDegrees, double elevationDegrees);
  void zoomCamera(double factor);  ///< > 1 moves closer
  [[nodiscard]] CameraPose cameraPose() const;
  void setCameraPose(const CameraPose& pose);

  /// Renders the current view at full detail, at the widget's size in physical pixels, and
  /// returns it (device pixel ratio set). Used for screenshots, tests and benchmarks.
  [[nodiscard]] QImage renderImage();

  /// Marks a point in the view (a click sets it to the picked point); nullopt hides the marker.
  void setPickMarker(const std::optional<Eigen::Vector3f>& position);
  [[nodiscard]] bool pickMarkerVisible() const;

  /// Picks the point under `widgetPosition` (logical pixels); nullopt over background.
  [[nodiscard]] std::optional<PickedPoint> pickAt(QPoint widgetPosition);

  [[nodiscard]] double lastFrameMilliseconds() const { return lastFrameMs_; }
  [[nodiscard]] bool lastFrameWasLowDetail() const { return lastFrameLowDetail_; }
  [[nodiscard]] QSize renderPixelSize() const;

  /// The view's own mouse gestures and keys, as the help lists them (the key handling reads the same table).
  [[nodiscard]] static std::vector<Binding> bindings();

 signals:
  void pointPicked(const pomeseg::widgets::PickedPoint& point);
  /// phase: 0 begin, 1 move, 2 end; `position` in device pixels, y down.
  void stroke(int phase, QPointF position, Qt::KeyboardModifiers modifiers);
  void pickMissed(QPoint widgetPosition);
  void frameRendered(double milliseconds, bool lowDetail);
  void cameraChanged();
  /// setColorMode changed the mode (the menus and the Scan dock's Show box follow it).
  void colorModeChanged(pomeseg::widgets::ColorMode mode);

 protected:
  void paintEvent(QPaintEvent* event) override;
  void drawStrokeOutline(QPainter& painter) const;
  /// Paints the overlay's labels on `frame` (device pixels) at their projected anchors; behind the camera: none.
  void drawLabels(QImage& frame) const;
  /// Where resetCamera looks (per up axis), and the up axis as a vector.
  [[nodiscard]] Eigen::Vector3d defaultViewDirection() const;
  [[nodiscard]] Eigen::Vector3d upVector() const;
  void resizeEvent(QResizeEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;
  void mouseDoubleClickEvent(QMouseEvent* event) override;
  void wheelEvent(QWheelEvent* event) override;
  void keyPressEvent(QKeyEvent* event) override;

 private:
  void requestRender();
  void renderFrame(bool lowDetail);
  [[nodiscard]] bool wantLowDetail() const;
  void forwardMouse(QMouseEvent* event, unsigned long vtkEvent);
  [[nodiscard]] QPoint toVtk(QPointF widgetPosition) const;
  void centreRotationOn(const Eigen::Vector3f& point);
  void fitBoxInView(const core::Bounds& box);

  std::unique_ptr<OffscreenRenderSurface> surface_;
  vtkRenderer* renderer_ = nullptr;  // owned by surface_'s window (smart pointer inside)
  std::unique_ptr<PointCloudLayer> layer_;
  std::unique_ptr<PointCloudLayer> context_;  ///< draws contextCloud_ while contextVisible_
  std::shared_ptr<const core::PointCloud> contextCloud_;
  bool contextVisible_ = true;
  bool labelsVisible_ = true;
  std::unique_ptr<OverlayLayer> overlay_;
  std::unique_ptr<OverlayLayer> armOverlay_;
  std::unique_ptr<ScalarBarLayer> scalarBar_;
  std::optional<ScalarBarSpec> externalBar_;  ///< set by setScalarBar; the height colouring's bar takes precedence
  bool cameraMovedByUser_ = false;
  std::optional<annotation::SelectionShape> strokeOutline_;  ///< the labelling tool, drawn while a stroke lasts
  bool strokeMode_ = false;
  bool stroking_ = false;
  struct VtkParts;
  std::unique_ptr<VtkParts> vtk_;

  QImage frame_;
  bool dirty_ = true;
  bool lastFrameLowDetail_ = false;
  double lastFrameMs_ = 0.0;
  double pointSize_ = 2.0;
  UpAxis upAxis_ = UpAxis::PlusZ;

  Qt::MouseButton pressedButton_ = Qt::NoButton;
  QPointF pressPosition_;
  bool dragging_ = false;
  QTimer wheelSettle_;  ///< full detail returns this long after the last wheel step
};

}  // namespace pomeseg::widgets

Q_DECLARE_METATYPE(pomeseg::widgets::PickedPoint)
