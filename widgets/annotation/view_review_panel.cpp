#include "widgets/annotation/view_review_panel.h"

#include "engine/annotation/run_labels.h"
#include "engine/annotation/run_views.h"
#include "engine/annotation/training_export.h"
#include "engine/io/image_io.h"
#include "widgets/annotation/annotation_session.h"

#include <QHBoxLayout>
#include <QImage>
#include <QMouseEvent>
#include <QPixmap>
#include <QPushButton>
#include <QRubberBand>
#include <QScrollArea>
#include <QVBoxLayout>

#include <algorithm>

namespace pomeseg::widgets {
namespace {

QImage toQImage(const core::ImageRgb8& image) {
  QImage out(image.width, image.height, QImage::Format_RGB888);
  for (int v = 0; v < image.height; ++v) {
    std::copy_n(image.data.begin() + static_cast<std::ptrdiff_t>(image.index(0, v)), 3 * image.width, out.scanLine(v));
  }
  return out;
}

}  // namespace

ViewReviewPanel::ViewReviewPanel(AnnotationSession* session, std::function<bool()> ensureAnnotating, QWidget* parent)
    : QWidget(parent), session_(session), ensureAnnotating_(std::move(ensureAnnotating)) {
  setObjectName(QStringLiteral("ViewReview"));
  auto* layout = new QVBoxLayout(this);
  auto* buttons = new QHBoxLayout;
  previous_ = new QPushButton(tr("◀ Previous view"), this);
  next_ = new QPushButton(tr("Next view ▶"), this);
  caption_ = new QLabel(tr("Open a run's map.pcd to review its views"), this);
  caption_->setWordWrap(true);
  buttons->addWidget(previous_);
  buttons->addWidget(next_);
  layout->addLayout(buttons);
  layout->addWidget(caption_);
  auto* scroll = new QScrollArea(this);
  image_ = new QLabel(scroll);
  image_->setObjectName(QStringLiteral("ViewReviewImage"));
  image_->setToolTip(
      tr("Drag a rectangle to give the points behind it the current class and instance (Ctrl+Z undoes)"));
  image_->installEventFilter(this);
  scroll->setWidget(image_);
  layout->addWidget(scroll, 1);
  band_ = new QRubberBand(QRubberBand::Rectangle, image_);
  connect(previous_, &QPushButton::clicked, this, [this] { showView(current_ - 1); });
  connect(next_, &QPushButton::clicked, this, [this] { showView(current_ + 1); });
  if (session_ != nullptr) {
    connect(session_, &AnnotationSession::labelsChanged, this, [this] { refresh(); });
  }
  previous_->setEnabled(false);
  next_->setEnabled(false);
}

ViewReviewPanel::~ViewReviewPanel() = default;

QString ViewReviewPanel::setRun(const std::filesystem::path& run) {
  views_.clear();
  colors_.clear();
  picker_.reset();
  masks_.reset();
  current_ = -1;
  run_ = run;
  image_->clear();
  if (run.empty()) {
    caption_->setText(tr("Open a run's map.pcd to review its views"));
    return {};
  }
  try {
    const core::ClassTable table = core::ClassTable::standard();
    annotation::RunLabels labels = annotation::pointEstimateLabels(run, table);
    map_ = std::make_shared<const core::PointCloud>(std::move(labels.map));
    estimate_ = std::move(labels.labels);
    const std::filesystem::path session = annotation::sessionOfRun(run);
    std::vector<std::string> colorFiles;
    views_ = annotation::runViews(run, session, &colorFiles);
    for (const auto& file : colorFiles) {
      colors_.push_back(io::readColorImage(session / file));
    }
    picker_ = std::make_unique<annotation::MapPixelPicker>(*map_);
  } catch (const std::exception& e) {
    views_.clear();
    const QString error = QString::fromUtf8(e.what());
    caption_->setText(tr("No views to review: %1").arg(error));
    return error;
  }
  showView(0);
  return {};
}

void ViewReviewPanel::showView(int index) {
  if (views_.empty()) {
    return;
  }
  current_ = std::clamp(index, 0, viewCount() - 1);
  previous_->setEnabled(current_ > 0);
  next_->setEnabled(current_ + 1 < viewCount());
  refresh();
}

void ViewReviewPanel::refresh() {
  if (current_ < 0 || current_ >= viewCount()) {
    return;
  }
  const core::ClassTable table = core::ClassTable::standard();
  const core::PointLabels* labels = &estimate_;
  if (session_ != nullptr && session_->active()) {
    const core::PointLabels& current = session_->document().labels();
    if (current.size() == map_->size() &&
        std::any_of(current.classes.begin(), current.classes.end(), [](std::uint16_t c) { return c != 0; })) {
      labels = &current;
    }
  }
  const annotation::ViewMaskOptions options;
  const annotation::LabelledSurface surface(*map_, *labels, options.surfaceTolerance);
  const auto shapes = annotation::instanceShapes(*map_, *labels, table);
  masks_ = std::make_unique<annotation::ViewMasks>(
      annotation::propagateToView(surface, shapes, views_[static_cast<std::size_t>(current_)], options));
  const core::ImageRgb8& color = colors_[static_cast<std::size_t>(current_)];
  const core::ImageRgb8 shown = color.width == masks_->instances.width && color.height == masks_->instances.height
                                    ? annotation::maskOverlay(*masks_, color)
                                    : color;
  image_->setPixmap(QPixmap::fromImage(toQImage(shown)));
  image_->resize(image_->pixmap().size());
  caption_->setText(tr("View %1 of %2 (frame %3): %4 instance(s); %5 labels")
                        .arg(current_ + 1)
                        .arg(viewCount())
                        .arg(views_[static_cast<std::size_t>(current_)].index)
                        .arg(masks_->objects.size())
                        .arg(labels == &estimate_ ? tr("the run's point estimate") : tr("the annotation's")));
}

std::size_t ViewReviewPanel::fixRectangle(const QRect& rectangle) {
  if (current_ < 0 || session_ == nullptr || (ensureAnnotating_ && !ensureAnnotating_()) || !session_->active() ||
      session_->document().labels().size() != map_->size()) {
    emit logLine(tr("2D fix not applied: annotate the run's map (its map.pcd shown) first"));
    return 0;
  }
  const annotation::CapturedView& view = views_[static_cast<std::size_t>(current_)];
  const QRect clipped = rectangle.normalized().intersected(QRect(0, 0, view.intrinsics.width, view.intrinsics.height));
  std::vector<std::pair<int, int>> pixels;
  for (int v = clipped.top(); v <= clipped.bottom(); ++v) {
    for (int u = clipped.left(); u <= clipped.right(); ++u) {
      pixels.emplace_back(u, v);
    }
  }
  const std::vector<std::uint32_t> points = picker_->pointsAt(view, pixels);
  const std::size_t changed = session_->label(points, false, tr("2D fix in view %1").arg(current_ + 1));
  emit logLine(tr("2D fix in view %1: %2 point(s) relabelled").arg(current_ + 1).arg(changed));
  refresh();
  return changed;
}

bool ViewReviewPanel::eventFilter(QObject* watched, QEvent* event) {
  if (watched == image_) {
    if (event->type() == QEvent::MouseButtonPress) {
      dragStart_ = static_cast<QMouseEvent*>(event)->position().toPoint();
      dragging_ = true;
      band_->setGeometry(QRect(dragStart_, QSize()));
      band_->show();
      return true;
    }
    if (event->type() == QEvent::MouseMove && dragging_) {
      band_->setGeometry(QRect(dragStart_, static_cast<QMouseEvent*>(event)->position().toPoint()).normalized());
      return true;
    }
    if (event->type() == QEvent::MouseButtonRelease && dragging_) {
      dragging_ = false;
      band_->hide();
      const QRect r(dragStart_, static_cast<QMouseEvent*>(event)->position().toPoint());
      if (r.normalized().width() > 1 && r.normalized().height() > 1) {
        (void)fixRectangle(r);
      }
      return true;
    }
  }
  return QWidget::eventFilter(watched, event);
}

}  // namespace pomeseg::widgets
