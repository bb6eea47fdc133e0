// Rendering of the 3D view, checked by pixels and against a baseline image (real window, Xvfb).
#include "widgets/view/point_cloud_view.h"

#include "tests/support/gui_test_main.h"
#include "tests/support/image_compare.h"
#include "tests/widgets/view/view_test_helpers.h"
#include "widgets/view/scene_overlay.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace pomeseg::test {
namespace {

using widgets::ColorMode;
using widgets::UpAxis;

class PointCloudViewTest : public VtkCleanTest {};

QColor pixelAt(const QImage& image, QPointF logical) {
  const double ratio = image.devicePixelRatio();
  return image.pixelColor(static_cast<int>(logical.x() * ratio), static_cast<int>(logical.y() * ratio));
}

TEST_F(PointCloudViewTest, RendersAKnownCloudWithTheRightColoursInTheRightPlaces) {
  auto view = makeView(QSize(400, 300));
  view->setPointSize(3);
  view->setCloud(knownPlane(), UpAxis::MinusY);
  const QImage image = view->renderImage();
  ASSERT_EQ(image.size(), QSize(400, 300) * expectedPixelRatio());
  EXPECT_DOUBLE_EQ(image.devicePixelRatio(), expectedPixelRatio());

  // Reset fits the plane's box to 85% of the view: x 30..370, y 22..278 px. Left half red, right
  // half green, top band (y < -0.2 m, y points down) blue, corners background. Not mirrored, not
  // flipped.
  const auto where = [&](QPointF p) {
    return pixelAt(image, p).name().toStdString() + " at " + std::to_string(p.x()) + "," + std::to_string(p.y());
  };
  EXPECT_TRUE(colorNear(pixelAt(image, {140, 160}), Qt::red, 8)) << where({140, 160});
  EXPECT_TRUE(colorNear(pixelAt(image, {260, 160}), Qt::green, 8)) << where({260, 160});
  EXPECT_TRUE(colorNear(pixelAt(image, {200, 42}), Qt::blue, 8)) << where({200, 42});
  EXPECT_TRUE(colorNear(pixelAt(image, {200, 75}), Qt::red, 8) || colorNear(pixelAt(image, {200, 75}), Qt::green, 8))
      << where({200, 75});
  EXPECT_TRUE(colorNear(pixelAt(image, {20, 150}), Qt::black, 4)) << where({20, 150});
  EXPECT_TRUE(colorNear(pixelAt(image, {380, 150}), Qt::black, 4)) << where({380, 150});
  EXPECT_TRUE(colorNear(pixelAt(image, {140, 225}), Qt::red, 8)) << where({140, 225});
  for (const QPointF corner : {QPointF(5, 5), QPointF(395, 5), QPointF(5, 295), QPointF(395, 295)}) {
    EXPECT_TRUE(colorNear(pixelAt(image, corner), Qt::black, 4)) << where(corner);
  }
  // The plane covers about 0.85 x 0.85 = 72% of the view.
  const double covered = foregroundFraction(image, Qt::black);
  EXPECT_GT(covered, 0.66);
  EXPECT_LT(covered, 0.78);
  const std::string name = "known_plane_" + std::to_string(image.width()) + "x" + std::to_string(image.height());
  const std::string problem = checkAgainstBaseline(image, "widgets/view/baselines", name);
  EXPECT_TRUE(problem.empty()) << problem;
}

TEST_F(PointCloudViewTest, ZUpConventionPutsPositiveZAtTheTop) {
  auto view = makeView(QSize(300, 300));
  auto cloud = std::make_shared<core::PointCloud>();
  for (int i = 0; i <= 100; ++i) {
    for (int k = 0; k <= 100; ++k) {  // a vertical wall at x = 1 facing the robot: red above z = 0.5, blue below
      const float z = 0.01F * k;
      cloud->points.emplace_back(1.F, 0.01F * i, z);
      cloud->colors.push_back(z > 0.5F ? core::Rgb8{255, 0, 0} : core::Rgb8{0, 0, 255});
    }
  }
  cloud->width = static_cast<std::uint32_t>(cloud->points.size());
  view->setPointSize(4);
  view->setCloud(cloud, UpAxis::PlusZ);
  const QImage image = view->renderImage();
  EXPECT_TRUE(colorNear(pixelAt(image, {150, 110}), Qt::red, 8)) << pixelAt(image, {150, 110}).name().toStdString();
  EXPECT_TRUE(colorNear(pixelAt(image, {150, 190}), Qt::blue, 8)) << pixelAt(image, {150, 190}).name().toStdString();
}

TEST_F(PointCloudViewTest, UniformAndHeightColouring) {
  auto view = makeView(QSize(400, 300));
  view->setPointSize(3);
  view->setCloud(knownPlane(), UpAxis::MinusY);
  view->setUniformColor(QColor(255, 255, 0));
  view->setColorMode(ColorMode::Uniform);
  QImage image = view->renderImage();
  EXPECT_TRUE(colorNear(pixelAt(image, {140, 160}), QColor(255, 255, 0), 8));
  EXPECT_TRUE(colorNear(pixelAt(image, {260, 160}), QColor(255, 255, 0), 8));

  // Height in the camera frame is -y: the top row is the highest (viridis yellow), the bottom the
  // lowest (viridis purple).
  view->setColorMode(ColorMode::Height);
  image = view->renderImage();
  const QColor top = pixelAt(image, {200, 30});
  const QColor bottom = pixelAt(image, {200, 270});
  EXPECT_GT(top.red() + top.green(), 400) << top.name().toStdString();
  EXPECT_LT(bottom.green(), 60) << bottom.name().toStdString();
  EXPECT_GT(bottom.blue(), bottom.green()) << bottom.name().toStdString();
}

TEST_F(PointCloudViewTest, CloudWithoutColourFallsBackToHeight) {
  auto view = makeView();
  auto cloud = std::make_shared<core::PointCloud>(*knownPlane());
  cloud->colors.clear();
  view->setCloud(cloud, UpAxis::MinusY);
  EXPECT_EQ(view->colorMode(), ColorMode::Rgb);
  EXPECT_EQ(view->effectiveColorMode(), ColorMode::Height);
  EXPECT_GT(foregroundFraction(view->renderImage(), Qt::black), 0.25);
}

TEST_F(PointCloudViewTest, AFileOpensFacingItsPrincipalPlaneFromTheSensorsSide) {
  // A 20 cm disc 1 m in front of the origin (the sensor) along z, tilted 10°: a camera-frame patch of skin, which the
  // default base-frame view (along +x) sees edge-on.
  auto cloud = std::make_shared<core::PointCloud>();
  const Eigen::Vector3d centre(0.0, 0.0, 1.0);
  const Eigen::Vector3d normal = Eigen::Vector3d(std::sin(0.1745), 0.0, -std::cos(0.1745)).normalized();
  const Eigen::Vector3d u = normal.unitOrthogonal();
  const Eigen::Vector3d v = normal.cross(u);
  for (int i = -40; i <= 40; ++i) {
    for (int j = -40; j <= 40; ++j) {
      if (i * i + j * j <= 1600) {
        cloud->points.push_back((centre + 0.0025 * i * u + 0.0025 * j * v).cast<float>());
        cloud->colors.push_back({220, 60, 60});
      }
    }
  }
  auto view = makeView();
  view->setCloud(cloud, UpAxis::PlusZ);
  const double edgeOn = foregroundFraction(view->renderImage(), Qt::black);
  view->facePrincipalPlane();
  const widgets::CameraPose pose = view->cameraPose();
  const Eigen::Vector3d looking = (pose.focalPoint - pose.position).normalized();
  EXPECT_GT(std::abs(looking.dot(normal)), 0.999) << "the camera looks along the plane's normal";
  EXPECT_LT((pose.position - Eigen::Vector3d::Zero()).norm(), (pose.focalPoint - Eigen::Vector3d::Zero()).norm())
      << "from the origin's (the sensor's) side";
  const double facing = foregroundFraction(view->renderImage(), Qt::black);
  EXPECT_GT(facing, 1.15 * edgeOn) << edgeOn << " vs " << facing;  // the disc, not its edge (both fitted to the view)
  // A ball has no principal plane: the view stays.
  view->setCloud(randomCloud(3000), UpAxis::PlusZ);
  const widgets::CameraPose before = view->cameraPose();
  view->facePrincipalPlane();
  EXPECT_LT((view->cameraPose().position - before.position).norm(), 1e-9);
}

/// Halfway between the camera and its focal point, and a direction across the view there: where a test puts geometry
/// over the cloud.
Eigen::Vector3f midway(const widgets::CameraPose& pose) {
  return (0.5 * (pose.position + pose.focalPoint)).cast<float>();
}
Eigen::Vector3f across(const widgets::CameraPose& pose) {
  return (pose.focalPoint - pose.position).normalized().unitOrthogonal().cast<float>();
}

/// The known plane in a fresh view: its frame with nothing over it, the camera, where a test puts geometry over it
/// (midway, across) and the frame's centre pixel.
struct PlaneScene {
  std::unique_ptr<widgets::PointCloudView> view;
  QImage bare;
  widgets::CameraPose pose;
  Eigen::Vector3f mid;
  Eigen::Vector3f side;
  QPoint centre;
};

PlaneScene planeScene() {
  PlaneScene scene;
  scene.view = makeView();
  scene.view->setCloud(knownPlane(), UpAxis::MinusY);
  scene.bare = scene.view->renderImage();
  scene.pose = scene.view->cameraPose();
  scene.mid = midway(scene.pose);
  scene.side = across(scene.pose);
  scene.centre = QPoint(scene.bare.width() / 2, scene.bare.height() / 2);
  return scene;
}

TEST_F(PointCloudViewTest, AppleSurfacesCanBeHiddenToSeeThePointsUnderThem) {
  const auto [view, bare, pose, mid, side, centre] = planeScene();
  // A large magenta triangle between the camera and the plane, through the view's centre.
  const Eigen::Vector3f other = (pose.focalPoint - pose.position).normalized().cast<float>().cross(side);
  widgets::SceneOverlay overlay;
  widgets::SceneOverlay::Mesh mesh;
  const float size = static_cast<float>((pose.position - pose.focalPoint).norm());
  mesh.vertices = {mid - size * side - size * other, mid + size * side - size * other, mid + size * other};
  mesh.colors.assign(3, core::Rgb8{255, 0, 255});
  mesh.faces = {{0, 1, 2}};
  overlay.meshes.push_back(mesh);
  view->setOverlay(overlay);
  const QImage covered = view->renderImage();
  EXPECT_FALSE(colorNear(covered.pixelColor(centre), bare.pixelColor(centre), 20)) << "the surface is drawn";
  view->setSurfacesVisible(false);
  EXPECT_FALSE(view->surfacesVisible());
  const QImage hidden = view->renderImage();
  EXPECT_TRUE(colorNear(hidden.pixelColor(centre), bare.pixelColor(centre), 4)) << "hidden: the points show";
  // A new overlay keeps the choice; showing again draws it.
  view->setOverlay(overlay);
  EXPECT_TRUE(colorNear(view->renderImage().pixelColor(centre), bare.pixelColor(centre), 4));
  view->setSurfacesVisible(true);
  EXPECT_FALSE(colorNear(view->renderImage().pixelColor(centre), bare.pixelColor(centre), 20));
}

TEST(SceneOverlayGeometry, ACapsulesVerticesLieAtItsRadiusFromItsAxis) {
  widgets::SceneOverlay::Mesh mesh;
  const Eigen::Vector3f a(0.1F, 0.2F, 0.3F);
  const Eigen::Vector3f b(0.4F, 0.2F, 0.7F);
  widgets::addCapsule(mesh, a, b, 0.05F, core::Rgb8{1, 2, 3}, 8);
  ASSERT_EQ(mesh.vertices.size(), 10U * 8U);
  EXPECT_EQ(mesh.colors.size(), mesh.vertices.size());
  for (const auto& v : mesh.vertices) {
    const float t = std::clamp((v - a).dot(b - a) / (b - a).squaredNorm(), 0.0F, 1.0F);
    EXPECT_NEAR((v - (a + t * (b - a))).norm(), 0.05F, 1e-5F);
  }
  for (const auto& f : mesh.faces) {
    for (const std::uint32_t i : f) {
      EXPECT_LT(i, mesh.vertices.size());
    }
  }
  widgets::SceneOverlay::Mesh sphere;
  widgets::addCapsule(sphere, a, a, 0.02F, core::Rgb8{1, 2, 3});
  for (const auto& v : sphere.vertices) {
    EXPECT_NEAR((v - a).norm(), 0.02F, 1e-5F) << "a == b: a sphere";
  }
}

TEST(SceneOverlayGeometry, TheBoundsHoldEveryLineMarkerMeshAndSolidButNotTheLabels) {
  widgets::SceneOverlay overlay;
  EXPECT_TRUE(overlay.bounds().empty());
  overlay.lines.push_back({{0.F, 0.F, 0.F}, {1.F, 0.F, 0.F}, {}});
  overlay.thickLines.push_back({{0.F, -2.F, 0.F}, {0.F, 0.F, 0.F}, {}});
  overlay.markers.push_back({{0.F, 0.F, 3.F}, {}});
  overlay.meshes.push_back({{{-4.F, 0.F, 0.F}}, {}, {}});
  overlay.solids.emplace_back();
  widgets::addCapsule(overlay.solids.back(), {0.F, 5.F, 0.F}, {0.F, 5.F, 0.F}, 0.5F, {});
  overlay.labels.push_back({{100.F, 100.F, 100.F}, "#1", {}});
  const core::Bounds box = overlay.bounds();
  EXPECT_FLOAT_EQ(box.min.x(), -4.F);
  EXPECT_FLOAT_EQ(box.max.x(), 1.F);
  EXPECT_FLOAT_EQ(box.min.y(), -2.F);
  EXPECT_NEAR(box.max.y(), 5.5F, 1e-5F);
  EXPECT_FLOAT_EQ(box.max.z(), 3.F);
}

TEST_F(PointCloudViewTest, SolidVolumesAreDrawnOpaqueAndStayWhenSurfacesAreHidden) {
  const auto [view, bare, pose, mid, side, centre] = planeScene();
  widgets::SceneOverlay overlay;
  overlay.solids.emplace_back();
  widgets::addCapsule(overlay.solids.back(), mid - 0.1F * side, mid + 0.1F * side, 0.05F, core::Rgb8{255, 0, 255});
  view->setOverlay(overlay);
  view->setSurfacesVisible(false);  // the apples' switch: not the arm's
  const QImage drawn = view->renderImage();
  EXPECT_FALSE(colorNear(drawn.pixelColor(centre), bare.pixelColor(centre), 20))
      << saveForInspection(drawn, "solid_capsule");
}

TEST_F(PointCloudViewTest, AppleIdsAreDrawnAsLabelsThatCanBeHidden) {
  auto view = makeView();
  view->setCloud(knownPlane(), UpAxis::MinusY);
  const widgets::CameraPose pose = view->cameraPose();
  widgets::SceneOverlay overlay;
  overlay.labels.push_back({pose.focalPoint.cast<float>(), "#12", core::Rgb8{255, 0, 255}});
  // Leaves in front of the apple: a plane nearer to the camera than the label's anchor hides nothing of the label.
  auto leaves = std::make_shared<core::PointCloud>(*knownPlane());
  const Eigen::Vector3f towardsCamera = (pose.position - pose.focalPoint).normalized().cast<float>();
  for (auto& p : leaves->points) {
    p += 0.2F * towardsCamera;
  }
  leaves->colors.assign(leaves->size(), core::Rgb8{90, 90, 90});
  const auto magenta = [](const QImage& image) { return pixelsNear(image, QColor(255, 0, 255), 40); };
  EXPECT_EQ(magenta(view->renderImage()), 0);
  view->setOverlay(overlay);
  view->setContext(leaves);
  const QImage labelled = view->renderImage();
  EXPECT_GT(magenta(labelled), 15) << "the label's text" << saveForInspection(labelled, "apple_id_label");
  view->setLabelsVisible(false);
  EXPECT_FALSE(view->labelsVisible());
  EXPECT_EQ(magenta(view->renderImage()), 0);
  view->setOverlay(overlay);  // a new overlay keeps the choice
  EXPECT_EQ(magenta(view->renderImage()), 0);
  view->setLabelsVisible(true);
  EXPECT_GT(magenta(view->renderImage()), 15);
}

TEST_F(PointCloudViewTest, FilteredOutContextIsDrawnDimAndNotFramed) {
  // The plane's left half is the shown cloud, its right half (uncoloured) the context.
  auto shown = std::make_shared<core::PointCloud>();
  auto context = std::make_shared<core::PointCloud>();
  const auto plane = knownPlane();
  for (std::size_t i = 0; i < plane->size(); ++i) {
    if (plane->points[i].x() < 0.0F) {
      shown->points.push_back(plane->points[i]);
      shown->colors.push_back(plane->colors[i]);
    } else {
      context->points.push_back(plane->points[i]);
    }
  }
  auto view = makeView();
  view->setCloud(shown, UpAxis::MinusY);
  const widgets::CameraPose framed = view->cameraPose();
  const auto grey = [](const QImage& image) { return pixelsNear(image, QColor(84, 86, 92), 8); };
  const int before = grey(view->renderImage());
  view->setContext(context);
  const QImage withContext = view->renderImage();
  EXPECT_GT(grey(withContext), before + 500) << saveForInspection(withContext, "context_points");
  EXPECT_LT((view->cameraPose().position - framed.position).norm(), 1e-9) << "the context does not move the camera";
  EXPECT_EQ(view->shownPoints(), shown->size()) << "nor counts as shown";
  view->setContextVisible(false);
  EXPECT_LT(grey(view->renderImage()), before + 20);
  EXPECT_EQ(view->context(), context) << "hidden, not forgotten";
  view->setContextVisible(true);
  EXPECT_GT(grey(view->renderImage()), before + 500);
  view->updateCloud(shown);
  EXPECT_EQ(view->context(), context) << "a live update keeps it";
  view->setCloud(shown, UpAxis::MinusY);
  EXPECT_EQ(view->context(), nullptr) << "a new cloud has no context";
}

TEST_F(PointCloudViewTest, PointSizeChangesCoverage) {
  auto view = makeView();
  view->setCloud(randomCloud(2000), UpAxis::PlusZ);
  view->setPointSize(1);
  const double small = foregroundFraction(view->renderImage(), Qt::black);
  view->setPointSize(6);
  const double large = foregroundFraction(view->renderImage(), Qt::black);
  EXPECT_GT(large, small * 4.0) << small << " vs " << large;
  view->setPointSize(100);
  EXPECT_DOUBLE_EQ(view->pointSize(), 20.0);  // clamped
}

TEST_F(PointCloudViewTest, NonFinitePointsAreSkipped) {
  auto view = makeView();
  auto cloud = std::make_shared<core::PointCloud>(*knownPlane());
  cloud->points[0] = Eigen::Vector3f(std::nanf(""), 0.F, 0.F);
  cloud->points[1] = Eigen::Vector3f(INFINITY, 0.F, 0.F);
  view->setCloud(cloud, UpAxis::MinusY);
  EXPECT_EQ(view->shownPoints(), cloud->size() - 2);
  EXPECT_GT(foregroundFraction(view->renderImage(), Qt::black), 0.25);
}

TEST_F(PointCloudViewTest, EmptyAndClearedViewsRenderBackground) {
  auto view = makeView();
  EXPECT_LT(foregroundFraction(view->renderImage(), Qt::black), 0.001);
  view->setCloud(knownPlane(), UpAxis::MinusY);
  EXPECT_GT(foregroundFraction(view->renderImage(), Qt::black), 0.25);
  view->setCloud(nullptr);
  EXPECT_EQ(view->shownPoints(), 0U);
  EXPECT_LT(foregroundFraction(view->renderImage(), Qt::black), 0.001);
  view->setCloud(std::make_shared<core::PointCloud>());
  EXPECT_LT(foregroundFraction(view->renderImage(), Qt::black), 0.001);
}

TEST_F(PointCloudViewTest, ResizeRendersAtTheNewSize) {
  auto view = makeView(QSize(320, 240));
  view->setCloud(knownPlane(), UpAxis::MinusY);
  EXPECT_EQ(view->renderImage().size(), QSize(320, 240) * expectedPixelRatio());
  view->setFixedSize(640, 200);
  QApplication::processEvents();
  const QImage wide = view->renderImage();
  EXPECT_EQ(wide.size(), QSize(640, 200) * expectedPixelRatio());
  EXPECT_GT(foregroundFraction(wide, Qt::black), 0.1);
  // Painting through Qt (grab) shows the same frame the view rendered.
  const QImage grabbed = view->grab().toImage();
  EXPECT_EQ(grabbed.size(), wide.size());
  EXPECT_LT(compareImages(grabbed, wide, 8).fractionDifferent, 0.01);
}

TEST_F(PointCloudViewTest, LargeCloudsKeepAReducedSubsetForInteraction) {
  auto view = makeView();
  view->setLevelOfDetailBudget(50'000);
  view->setCloud(randomCloud(300'000), UpAxis::PlusZ);
  EXPECT_EQ(view->shownPoints(), 300'000U);
  (void)view->renderImage();
  EXPECT_FALSE(view->lastFrameWasLowDetail());
  const QPointF centre(200, 150);
  sendMouse(view.get(), QEvent::MouseButtonPress, centre, Qt::LeftButton, Qt::LeftButton);
  sendMouse(view.get(), QEvent::MouseMove, centre + QPointF(30, 0), Qt::NoButton, Qt::LeftButton);
  view->repaint();
  EXPECT_TRUE(view->lastFrameWasLowDetail());
  sendMouse(view.get(), QEvent::MouseButtonRelease, centre + QPointF(30, 0), Qt::LeftButton, Qt::NoButton);
  view->repaint();
  EXPECT_FALSE(view->lastFrameWasLowDetail());
}

TEST_F(PointCloudViewTest, FullDetailDrawsEachPixelsNearestPointAndLooksTheSameAsDrawingAll) {
  // 300k points in a 400 x 300 view: above the threshold, only each pixel's nearest point is drawn.
  const auto cloud = randomCloud(300'000);
  const auto frameOf = [&](std::size_t fitAbove, double azimuth) {
    auto view = makeView();
    view->setNearestPerPixelAbove(fitAbove);
    view->setCloud(cloud, UpAxis::PlusZ);
    view->rotateCamera(azimuth, 0.0);
    const QImage image = view->renderImage();
    return std::make_pair(image, view->drawnPoints());
  };
  for (const double azimuth : {0.0, 35.0}) {
    const auto [all, drawnAll] = frameOf(std::numeric_limits<std::size_t>::max(), azimuth);
    const auto [nearest, drawnNearest] = frameOf(50'000, azimuth);
    EXPECT_EQ(drawnAll, 300'000U);
    const auto pixels = static_cast<std::size_t>(nearest.width()) * static_cast<std::size_t>(nearest.height());
    EXPECT_LE(drawnNearest, pixels);
    EXPECT_LT(drawnNearest, 300'000U / 2) << "most points share a pixel with a nearer one";
    const ImageDifference difference = compareImages(nearest, all, 24);
    EXPECT_LT(difference.fractionDifferent, 0.02) << "azimuth " << azimuth;  // measured: 0.6-0.8 %, 0.05 % at DPR 2
    if (difference.fractionDifferent >= 0.02) {
      (void)saveForInspection(nearest, "full_detail_nearest_per_pixel_" + std::to_string(static_cast<int>(azimuth)));
      (void)saveForInspection(all, "full_detail_all_points_" + std::to_string(static_cast<int>(azimuth)));
    }
  }
}

TEST_F(PointCloudViewTest, TheNearestPointsFollowTheCamera) {
  auto view = makeView();
  view->setCloud(randomCloud(300'000), UpAxis::PlusZ);
  (void)view->renderImage();
  const std::size_t before = view->drawnPoints();
  view->zoomCamera(0.3);  // farther: the cube covers a tenth of the pixels, so fewer points win one
  (void)view->renderImage();
  EXPECT_LT(view->drawnPoints(), before / 3);
  EXPECT_GT(view->drawnPoints(), 0U);
  view->setNearestPerPixelAbove(400'000);
  (void)view->renderImage();
  EXPECT_EQ(view->drawnPoints(), 300'000U) << "under the threshold every point is drawn again";
}

TEST_F(PointCloudViewTest, WheelZoomUsesLowDetailUntilItSettles) {
  auto view = makeView();
  view->setLevelOfDetailBudget(50'000);
  view->setCloud(randomCloud(200'000), UpAxis::PlusZ);
  (void)view->renderImage();
  sendWheel(view.get(), QPointF(200, 150), 120);
  view->repaint();
  EXPECT_TRUE(view->lastFrameWasLowDetail());
  QTest::qWait(400);  // the settle timer fires and asks for a full frame
  view->repaint();
  EXPECT_FALSE(view->lastFrameWasLowDetail());
}

TEST_F(PointCloudViewTest, SmallCloudsNeverDropDetail) {
  auto view = makeView();
  view->setCloud(randomCloud(1000), UpAxis::PlusZ);
  sendMouse(view.get(), QEvent::MouseButtonPress, {200, 150}, Qt::LeftButton, Qt::LeftButton);
  sendMouse(view.get(), QEvent::MouseMove, {240, 150}, Qt::NoButton, Qt::LeftButton);
  view->repaint();
  EXPECT_FALSE(view->lastFrameWasLowDetail());
  sendMouse(view.get(), QEvent::MouseButtonRelease, {240, 150}, Qt::LeftButton, Qt::NoButton);
}

TEST_F(PointCloudViewTest, HiDpiRendersAtPhysicalResolution) {
  auto view = makeView(QSize(200, 100));
  EXPECT_DOUBLE_EQ(view->devicePixelRatioF(), expectedPixelRatio());
  EXPECT_EQ(view->renderPixelSize(), QSize(200, 100) * expectedPixelRatio());
}

}  // namespace
}  // namespace pomeseg::test
