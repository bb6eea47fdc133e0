/// @brief AnnotationTest: a shown main window annotating a grey wall, with mouse-drag helpers (the annotation GUI
/// tests' fixture).
#pragma once

#include "tests/support/gui_test_main.h"
#include "tests/widgets/annotation/annotation_scenes.h"
#include "widgets/annotation/annotation_supervisor.h"
#include "widgets/view/point_cloud_view.h"
#include "widgets/window/main_window.h"

#include <QApplication>
#include <QMouseEvent>
#include <QTest>

#include <gtest/gtest.h>

#include <algorithm>
#include <memory>

namespace pomeseg::test {

class AnnotationTest : public WindowTest {
 public:
  using AnnotationSupervisor = widgets::AnnotationSupervisor;
  using MainWindow = widgets::MainWindow;

 protected:
  void SetUp() override {
    WindowTest::SetUp();
    window = std::make_unique<MainWindow>();
    window->resize(1100, 800);
    window->show();
    ASSERT_TRUE(QTest::qWaitForWindowExposed(window.get()));
    cloud = wall(200);
    window->view()->setCloud(cloud);
    (void)window->view()->renderImage();
    annotation = window->annotation();
    ASSERT_NE(annotation, nullptr);
    ASSERT_TRUE(annotation->begin().isEmpty());
  }
  void TearDown() override {
    window.reset();
    WindowTest::TearDown();
  }
  /// Drags the left button over the view through `points` (widget coordinates).
  void drag(const std::vector<QPoint>& points, Qt::KeyboardModifiers modifiers = Qt::NoModifier) {
    QWidget* v = window->view();
    QTest::mousePress(v, Qt::LeftButton, modifiers, points.front());
    for (std::size_t i = 1; i < points.size(); ++i) {
      QMouseEvent move(QEvent::MouseMove, QPointF(points[i]), v->mapToGlobal(QPointF(points[i])), Qt::NoButton,
                       Qt::LeftButton, modifiers);
      QApplication::sendEvent(v, &move);
    }
    QTest::mouseRelease(v, Qt::LeftButton, modifiers, points.back());
  }
  [[nodiscard]] std::size_t labelled(std::uint16_t cls) const {
    const auto& c = annotation->session()->document().labels().classes;
    return static_cast<std::size_t>(std::count(c.begin(), c.end(), cls));
  }
  std::unique_ptr<MainWindow> window;
  std::shared_ptr<core::PointCloud> cloud;
  AnnotationSupervisor* annotation = nullptr;
};

}  // namespace pomeseg::test
