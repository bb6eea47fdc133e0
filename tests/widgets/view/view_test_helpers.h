/// @brief Known clouds and event helpers shared by the 3D view tests.
#pragma once

#include "engine/core/point_cloud.h"
#include "widgets/view/point_cloud_view.h"

#include <QApplication>
#include <QMouseEvent>
#include <QTest>
#include <QWheelEvent>

#include <memory>

namespace pomeseg::test {

/// A plane at z = 1 m in the camera optical frame (x right, y down): the left half (x < 0) red,
/// the right half green, and a blue band across the top (y < -0.2). 201 x 151 points, 4 mm apart.
inline std::shared_ptr<const core::PointCloud> knownPlane() {
  auto cloud = std::make_shared<core::PointCloud>();
  for (int j = 0; j <= 150; ++j) {
    for (int i = 0; i <= 200; ++i) {
      const float x = -0.4F + 0.004F * static_cast<float>(i);
      const float y = -0.3F + 0.004F * static_cast<float>(j);
      cloud->points.emplace_back(x, y, 1.0F);
      cloud->colors.push_back(y < -0.2F ? core::Rgb8{0, 0, 255}
                              : x < 0.F ? core::Rgb8{255, 0, 0}
                                        : core::Rgb8{0, 255, 0});
    }
  }
  cloud->width = static_cast<std::uint32_t>(cloud->points.size());
  return cloud;
}

/// `n` random points in a 1 m cube (fixed seed), coloured by position.
std::shared_ptr<const core::PointCloud> randomCloud(std::size_t n, unsigned seed = 7);

/// A view of `size` logical pixels, shown, with a black background and no orientation axes.
std::unique_ptr<widgets::PointCloudView> makeView(QSize size = QSize(400, 300));

/// Sends one mouse event (press / move / release / double click) at `pos`.
void sendMouse(QWidget* widget, QEvent::Type type, QPointF pos, Qt::MouseButton button, Qt::MouseButtons buttons,
               Qt::KeyboardModifiers modifiers = Qt::NoModifier);

/// Press at `from`, move in `steps` to `to`, release: a drag with `button`.
void drag(QWidget* widget, QPointF from, QPointF to, Qt::MouseButton button,
          Qt::KeyboardModifiers modifiers = Qt::NoModifier, int steps = 8);

void sendWheel(QWidget* widget, QPointF pos, int angleDelta);

/// Device pixel ratio the test run expects (POMESEG_EXPECT_DPR, default 1).
double expectedPixelRatio();

}  // namespace pomeseg::test
