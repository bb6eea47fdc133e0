/// @brief CameraPanel: the Camera dock — the last frame's colour and false-colour depth with its metre scale; a click
/// opens the image large.
#pragma once

#include <QImage>
#include <QRect>
#include <QWidget>

namespace pomeseg::widgets {

/// The last colour and depth images, side by side or one over the other (whichever shows them larger), the depth's
/// colour scale in metres under it. Clicking an image
/// opens it in a window of its own ("CameraImageDialog"), at up to twice its size within the screen.
///
/// Threading: GUI thread only.
class CameraPanel : public QWidget {
  Q_OBJECT

 public:
  explicit CameraPanel(QWidget* parent = nullptr);
  /// `depthFar`: metres at the far (purple) end of the depth image's false colour (near = yellow at 0 m).
  void setImages(const QImage& color, const QImage& depth, double depthFar = 1.5);
  [[nodiscard]] QImage colorImage() const { return color_; }
  [[nodiscard]] QImage depthImage() const { return depth_; }
  [[nodiscard]] double depthFar() const { return depthFar_; }
  /// Where the last paint drew each image (logical pixels; empty before a paint or without an image).
  [[nodiscard]] QRect colorRect() const { return colorRect_; }
  [[nodiscard]] QRect depthRect() const { return depthRect_; }
  /// Opens `image` large (the click's action); returns the window (deleted on close).
  QWidget* openLarge(const QImage& image, const QString& title);
  [[nodiscard]] QSize sizeHint() const override { return {440, 210}; }

 protected:
  void paintEvent(QPaintEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;

 private:
  void drawDepthScale(QPainter& painter, const QRect& under) const;

  QImage color_;
  QImage depth_;
  double depthFar_ = 1.5;
  QRect colorRect_;
  QRect depthRect_;
};

}  // namespace pomeseg::widgets
