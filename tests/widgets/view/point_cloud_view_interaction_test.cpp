// Mouse and keyboard interaction with the 3D view, and point picking (real window, Xvfb).
#include "tests/support/eigen_matchers.h"
#include "tests/support/gui_test_main.h"
#include "tests/widgets/view/view_test_helpers.h"
#include "widgets/view/point_cloud_view.h"

#include <QSignalSpy>
#include <QTest>

#include <gtest/gtest.h>

namespace pomeseg::test {
namespace {

using widgets::CameraPose;
using widgets::PickedPoint;
using widgets::UpAxis;

class PointCloudViewInteraction : public VtkCleanTest {
 protected:
  void SetUp() override {
    VtkCleanTest::SetUp();
    view = makeView(QSize(400, 300));
    view->setPointSize(3);
    view->setCloud(knownPlane(), UpAxis::MinusY);
    (void)view->renderImage();
    initial = view->cameraPose();
  }
  [[nodiscard]] double distance(const CameraPose& pose) const { return (pose.position - pose.focalPoint).norm(); }
  [[nodiscard]] Eigen::Vector3d direction(const CameraPose& pose) const {
    return (pose.focalPoint - pose.position).normalized();
  }

  std::unique_ptr<widgets::PointCloudView> view;
  CameraPose initial;
};

TEST_F(PointCloudViewInteraction, LeftDragRotatesAboutTheFocalPoint) {
  QSignalSpy changed(view.get(), &widgets::PointCloudView::cameraChanged);
  drag(view.get(), {200, 150}, {300, 150}, Qt::LeftButton);
  const CameraPose after = view->cameraPose();
  EXPECT_GT(changed.count(), 0);
  EXPECT_APPROX_WITHIN(after.focalPoint, initial.focalPoint, 1e-9);
  EXPECT_NEAR(distance(after), distance(initial), 1e-6);
  const double angle = std::acos(std::clamp(direction(after).dot(direction(initial)), -1.0, 1.0));
  EXPECT_GT(angle, 0.3) << "a 100 px drag should turn the camera noticeably";
}

TEST_F(PointCloudViewInteraction, ShiftDragAndMiddleDragPan) {
  drag(view.get(), {200, 150}, {260, 150}, Qt::LeftButton, Qt::ShiftModifier);
  CameraPose after = view->cameraPose();
  EXPECT_GT((after.focalPoint - initial.focalPoint).norm(), 0.05);
  EXPECT_APPROX_WITHIN(direction(after), direction(initial), 1e-6);
  const CameraPose beforeMiddle = after;
  drag(view.get(), {200, 150}, {200, 100}, Qt::MiddleButton);
  after = view->cameraPose();
  EXPECT_GT((after.focalPoint - beforeMiddle.focalPoint).norm(), 0.05);
  EXPECT_APPROX_WITHIN(direction(after), direction(initial), 1e-6);
}

TEST_F(PointCloudViewInteraction, WheelAndRightDragZoom) {
  sendWheel(view.get(), {200, 150}, 120);
  const double afterWheel = distance(view->cameraPose());
  EXPECT_LT(afterWheel, distance(initial) * 0.98);
  sendWheel(view.get(), {200, 150}, -240);
  EXPECT_GT(distance(view->cameraPose()), afterWheel * 1.05);
  const double beforeRight = distance(view->cameraPose());
  drag(view.get(), {200, 150}, {200, 100}, Qt::RightButton);  // drag up = closer
  EXPECT_LT(distance(view->cameraPose()), beforeRight * 0.95);
}

TEST_F(PointCloudViewInteraction, FramingABoxKeepsTheDirectionAndTheUsersMovesAreRemembered) {
  EXPECT_FALSE(view->cameraMovedByUser()) << "a new cloud starts unmoved";
  // A box four times the plane's size: framed from the same direction, every corner inside the view.
  core::Bounds box;
  box.extend(Eigen::Vector3f(-2.0F, -2.0F, 0.5F));
  box.extend(Eigen::Vector3f(2.0F, 2.0F, 3.0F));
  view->frameBounds(box);
  const CameraPose framed = view->cameraPose();
  EXPECT_APPROX_WITHIN(direction(framed), direction(initial), 1e-6);
  const annotation::ScreenProjection projection = view->screenProjection();
  for (int corner = 0; corner < 8; ++corner) {
    const auto ndc = projection.ndc(
        Eigen::Vector3d((corner & 1) != 0 ? 2.0 : -2.0, (corner & 2) != 0 ? 2.0 : -2.0, (corner & 4) != 0 ? 3.0 : 0.5));
    ASSERT_TRUE(ndc.has_value()) << "corner " << corner << " behind the camera";
    EXPECT_LE(std::abs(ndc->x()), 1.0) << "corner " << corner;
    EXPECT_LE(std::abs(ndc->y()), 1.0) << "corner " << corner;
  }
  EXPECT_FALSE(view->cameraMovedByUser()) << "framing is not the user's move";
  sendWheel(view.get(), {200, 150}, 120);
  EXPECT_TRUE(view->cameraMovedByUser());
  view->forgetCameraMoves();
  EXPECT_FALSE(view->cameraMovedByUser());
  drag(view.get(), {200, 150}, {260, 150}, Qt::LeftButton);
  EXPECT_TRUE(view->cameraMovedByUser());
  view->setCloud(knownPlane(), UpAxis::MinusY);
  EXPECT_FALSE(view->cameraMovedByUser());
}

TEST_F(PointCloudViewInteraction, KeysRotateZoomAndReset) {
  view->setFocus();
  QTest::keyClick(view.get(), Qt::Key_Left);
  EXPECT_NOT_APPROX_WITHIN(view->cameraPose().position, initial.position, 1e-6);
  QTest::keyClick(view.get(), Qt::Key_PageUp);
  QTest::keyClick(view.get(), Qt::Key_Up);
  QTest::keyClick(view.get(), Qt::Key_R);
  const CameraPose reset = view->cameraPose();
  EXPECT_APPROX_WITHIN(reset.position, initial.position, 1e-6);
  EXPECT_APPROX_WITHIN(reset.focalPoint, initial.focalPoint, 1e-6);
  const double size = view->pointSize();
  QTest::keyClick(view.get(), Qt::Key_Plus);
  EXPECT_DOUBLE_EQ(view->pointSize(), size + 1.0);
  QTest::keyClick(view.get(), Qt::Key_Minus);
  QTest::keyClick(view.get(), Qt::Key_Minus);
  EXPECT_DOUBLE_EQ(view->pointSize(), size - 1.0);
}

TEST_F(PointCloudViewInteraction, ClickPicksThePointUnderTheCursor) {
  QSignalSpy picked(view.get(), &widgets::PointCloudView::pointPicked);
  QSignalSpy missed(view.get(), &widgets::PointCloudView::pickMissed);
  sendMouse(view.get(), QEvent::MouseButtonPress, {140, 160}, Qt::LeftButton, Qt::LeftButton);
  sendMouse(view.get(), QEvent::MouseButtonRelease, {140, 160}, Qt::LeftButton, Qt::NoButton);
  ASSERT_EQ(picked.count(), 1);
  EXPECT_EQ(missed.count(), 0);
  const auto point = picked.at(0).at(0).value<PickedPoint>();
  // The plane (0.8 m wide) spans 340 px; (140, 160) is 60 px left of and 10 px below the centre.
  EXPECT_NEAR(point.position.z(), 1.0F, 1e-6F);
  EXPECT_NEAR(point.position.x(), -60.F * 0.8F / 340.F, 0.01F);
  EXPECT_NEAR(point.position.y(), 10.F * 0.6F / 255.F, 0.01F);
  ASSERT_TRUE(point.color.has_value());
  EXPECT_EQ(*point.color, (core::Rgb8{255, 0, 0}));
  EXPECT_EQ(view->cloud()->points[point.index], point.position);
  // The picked point is marked in yellow at the click.
  EXPECT_TRUE(view->pickMarkerVisible());
  const QImage image = view->renderImage();
  const QColor marked = image.pixelColor(QPoint(140, 160) * image.devicePixelRatio());
  EXPECT_GT(marked.red(), 200) << marked.name().toStdString();
  EXPECT_GT(marked.green(), 180) << marked.name().toStdString();
  EXPECT_LT(marked.blue(), 60) << marked.name().toStdString();
}

TEST_F(PointCloudViewInteraction, ClickOnBackgroundMisses) {
  QSignalSpy picked(view.get(), &widgets::PointCloudView::pointPicked);
  QSignalSpy missed(view.get(), &widgets::PointCloudView::pickMissed);
  sendMouse(view.get(), QEvent::MouseButtonPress, {10, 10}, Qt::LeftButton, Qt::LeftButton);
  sendMouse(view.get(), QEvent::MouseButtonRelease, {10, 10}, Qt::LeftButton, Qt::NoButton);
  EXPECT_EQ(picked.count(), 0);
  EXPECT_EQ(missed.count(), 1);
  EXPECT_FALSE(view->pickMarkerVisible());
}

TEST_F(PointCloudViewInteraction, ADragIsNotAPick) {
  QSignalSpy picked(view.get(), &widgets::PointCloudView::pointPicked);
  drag(view.get(), {140, 160}, {200, 160}, Qt::LeftButton);
  EXPECT_EQ(picked.count(), 0);
}

TEST_F(PointCloudViewInteraction, PickingWorksAfterRotation) {
  view->rotateCamera(25.0, 10.0);
  const auto point = view->pickAt(QPoint(200, 150));
  ASSERT_TRUE(point.has_value());
  EXPECT_NEAR(point->position.z(), 1.0F, 1e-6F);
  EXPECT_LT(point->position.head<2>().norm(), 0.05F) << "the centre of the view still shows the plane's centre";
}

TEST_F(PointCloudViewInteraction, DoubleClickCentresRotationOnThePickedPoint) {
  sendMouse(view.get(), QEvent::MouseButtonDblClick, {140, 160}, Qt::LeftButton, Qt::LeftButton);
  const CameraPose after = view->cameraPose();
  EXPECT_NEAR(after.focalPoint.z(), 1.0, 1e-6);
  EXPECT_NEAR(after.focalPoint.x(), -60.0 * 0.8 / 340.0, 0.01);
  EXPECT_APPROX_WITHIN(direction(after), direction(initial), 1e-6);
}

}  // namespace
}  // namespace pomeseg::test
