#include "tests/widgets/view/view_test_helpers.h"

#include <gtest/gtest.h>

#include <random>

namespace pomeseg::test {

std::shared_ptr<const core::PointCloud> randomCloud(std::size_t n, unsigned seed) {
  auto cloud = std::make_shared<core::PointCloud>();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.F, 1.F);
  cloud->points.reserve(n);
  cloud->colors.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3f p(u(rng), u(rng), u(rng));
    cloud->points.push_back(p);
    cloud->colors.push_back({static_cast<std::uint8_t>(255 * p.x()), static_cast<std::uint8_t>(255 * p.y()),
                             static_cast<std::uint8_t>(255 * p.z())});
  }
  cloud->width = static_cast<std::uint32_t>(n);
  return cloud;
}

std::unique_ptr<widgets::PointCloudView> makeView(QSize size) {
  auto view = std::make_unique<widgets::PointCloudView>();
  view->setFixedSize(size);
  view->setBackground(Qt::black, Qt::black);
  view->setOrientationAxesVisible(false);
  view->show();
  if (!QTest::qWaitForWindowExposed(view.get())) {
    ADD_FAILURE() << "the view window was not exposed";
  }
  return view;
}

void sendMouse(QWidget* widget, QEvent::Type type, QPointF pos, Qt::MouseButton button, Qt::MouseButtons buttons,
               Qt::KeyboardModifiers modifiers) {
  QMouseEvent event(type, pos, widget->mapToGlobal(pos), button, buttons, modifiers);
  QApplication::sendEvent(widget, &event);
}

void drag(QWidget* widget, QPointF from, QPointF to, Qt::MouseButton button, Qt::KeyboardModifiers modifiers,
          int steps) {
  sendMouse(widget, QEvent::MouseButtonPress, from, button, button, modifiers);
  for (int i = 1; i <= steps; ++i) {
    const QPointF p = from + (to - from) * (static_cast<double>(i) / steps);
    sendMouse(widget, QEvent::MouseMove, p, Qt::NoButton, button, modifiers);
  }
  sendMouse(widget, QEvent::MouseButtonRelease, to, button, Qt::NoButton, modifiers);
}

void sendWheel(QWidget* widget, QPointF pos, int angleDelta) {
  QWheelEvent event(pos, widget->mapToGlobal(pos), QPoint(), QPoint(0, angleDelta), Qt::NoButton, Qt::NoModifier,
                    Qt::NoScrollPhase, false);
  QApplication::sendEvent(widget, &event);
}

double expectedPixelRatio() {
  const QByteArray value = qgetenv("POMESEG_EXPECT_DPR");
  return value.isEmpty() ? 1.0 : value.toDouble();
}

}  // namespace pomeseg::test
