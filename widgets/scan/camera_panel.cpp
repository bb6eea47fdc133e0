#include "widgets/scan/camera_panel.h"

#include "widgets/scan/palette_gradient.h"

#include <QDialog>
#include <QGuiApplication>
#include <QLabel>
#include <QMouseEvent>
#include <QPainter>
#include <QScreen>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>

namespace pomeseg::widgets {
namespace {

constexpr int kTitleHeight = 18;
constexpr int kScaleHeight = 26;  // the depth's colour scale and its labels

}  // namespace

CameraPanel::CameraPanel(QWidget* parent) : QWidget(parent) {
  setMinimumSize(220, 110);
  setCursor(Qt::PointingHandCursor);
  setToolTip(tr("Click an image to open it large"));
}

void CameraPanel::setImages(const QImage& color, const QImage& depth, double depthFar) {
  color_ = color;
  depth_ = depth;
  depthFar_ = depthFar > 0.0 ? depthFar : 1.5;
  update();
}

void CameraPanel::paintEvent(QPaintEvent* /*event*/) {
  QPainter painter(this);
  painter.fillRect(rect(), palette().window());
  colorRect_ = {};
  depthRect_ = {};
  if (color_.isNull()) {
    painter.drawText(rect(), Qt::AlignCenter, tr("No frame yet"));
    return;
  }
  // Side by side in a wide dock, one over the other in a tall one: whichever shows the images larger.
  const QSize frame = color_.size();
  const auto shown = [&](QSize box) { return frame.scaled(box - QSize(6, kTitleHeight + 2), Qt::KeepAspectRatio); };
  const int room = height() - kScaleHeight;
  const bool stacked = shown({width(), room / 2}).width() > shown({width() / 2, room}).width() && !depth_.isNull();
  const QRect colorBox = stacked ? QRect(0, 0, width(), room / 2) : QRect(0, 0, width() / 2, room);
  const QRect depthBox =
      stacked ? QRect(0, room / 2, width(), room - room / 2) : QRect(width() / 2, 0, width() - width() / 2, room);
  const auto draw = [&](const QImage& image, QRect box, const QString& title) -> QRect {
    if (image.isNull()) {
      return {};
    }
    const QSize size = image.size().scaled(box.size() - QSize(6, kTitleHeight + 2), Qt::KeepAspectRatio);
    const QRect target(box.x() + (box.width() - size.width()) / 2, box.y() + kTitleHeight, size.width(), size.height());
    painter.drawImage(target, image);
    painter.setPen(palette().windowText().color());
    painter.drawText(QRect(box.x(), box.y(), box.width(), kTitleHeight - 2), Qt::AlignCenter, title);
    return target;
  };
  colorRect_ = draw(color_, colorBox, tr("colour"));
  depthRect_ = draw(depth_, depthBox, tr("depth"));
  if (!depthRect_.isEmpty()) {
    drawDepthScale(painter, depthRect_);
  }
}

void CameraPanel::drawDepthScale(QPainter& painter, const QRect& under) const {
  const QRect bar(under.left(), under.bottom() + 4, under.width(), 8);
  paintPaletteGradient(painter, bar, core::ScalarPalette::Viridis, true);  // near (0 m, left) yellow, as the image
  painter.setPen(palette().windowText().color());
  const int textTop = bar.bottom() + 1;
  const auto metres = [](double m) { return QString::number(m, 'g', 3); };
  painter.drawText(QRect(bar.left(), textTop, bar.width() / 3, 13), Qt::AlignLeft | Qt::AlignTop, tr("%1 m").arg(0));
  painter.drawText(QRect(bar.left() + bar.width() / 3, textTop, bar.width() / 3, 13), Qt::AlignHCenter | Qt::AlignTop,
                   metres(depthFar_ / 2.0));
  painter.drawText(QRect(bar.left() + 2 * bar.width() / 3, textTop, bar.width() - 2 * bar.width() / 3, 13),
                   Qt::AlignRight | Qt::AlignTop, tr("%1 m").arg(metres(depthFar_)));
}

void CameraPanel::mousePressEvent(QMouseEvent* event) {
  const QPoint at = event->position().toPoint();
  if (colorRect_.contains(at)) {
    openLarge(color_, tr("Camera colour (%1 × %2 px)").arg(color_.width()).arg(color_.height()));
  } else if (depthRect_.contains(at)) {
    openLarge(depth_, tr("Camera depth (%1 × %2 px; near = yellow, %3 m = purple)")
                          .arg(depth_.width())
                          .arg(depth_.height())
                          .arg(depthFar_, 0, 'g', 3));
  } else {
    QWidget::mousePressEvent(event);
  }
}

QWidget* CameraPanel::openLarge(const QImage& image, const QString& title) {
  auto* dialog = new QDialog(this);
  dialog->setObjectName(QStringLiteral("CameraImageDialog"));
  dialog->setAttribute(Qt::WA_DeleteOnClose);
  dialog->setWindowTitle(title);
  // Up to twice the image's size, within 90 % of the screen.
  const QScreen* screen = this->screen() != nullptr ? this->screen() : QGuiApplication::primaryScreen();
  const QSize room = screen != nullptr ? screen->availableSize() * 0.9 : QSize(1280, 960);
  const QSize shown = (image.size() * 2).boundedTo(image.size().scaled(room, Qt::KeepAspectRatio));
  auto* label = new QLabel(dialog);
  label->setPixmap(QPixmap::fromImage(image.scaled(shown, Qt::KeepAspectRatio, Qt::SmoothTransformation)));
  auto* layout = new QVBoxLayout(dialog);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(label);
  dialog->show();
  return dialog;
}

}  // namespace pomeseg::widgets
