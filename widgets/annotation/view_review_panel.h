/// @brief ViewReviewPanel: a run's views with their propagated masks over the colour image, one at a time; a
/// rectangle dragged on a view gives the map points behind it the current class and instance (one undo step).
#pragma once

#include "engine/annotation/view_masks.h"
#include "engine/core/image.h"

#include <QLabel>
#include <QPointer>
#include <QWidget>

#include <filesystem>
#include <functional>
#include <memory>
#include <vector>

class QPushButton;
class QRubberBand;

namespace pomeseg::widgets {

class AnnotationSession;

/// The 2D review of a run: its session's views (registered poses, depth, colour), the labels of the annotation
/// session — or, until anything is labelled, the run's point estimate — propagated to each view and drawn over it
/// (visible masks tinted, amodal outlines white). Prev / Next step through the views; dragging a rectangle on the
/// image labels the map points behind its pixels with the session's current class and instance, as one edit the
/// session's undo takes back, and the view is propagated again.
///
/// Threading: GUI thread only; propagation of one view runs on it (about 0.1 s at 640×480).
class ViewReviewPanel : public QWidget {
  Q_OBJECT

 public:
  /// `ensureAnnotating` is called before a fix: it starts annotating the shown cloud when needed (false: it could
  /// not, e.g. another cloud is shown).
  ViewReviewPanel(AnnotationSession* session, std::function<bool()> ensureAnnotating, QWidget* parent = nullptr);
  ~ViewReviewPanel() override;

  /// Loads the views of run folder `run` (its session from report.json); an empty path clears. Returns an error
  /// message (and shows it), or an empty string.
  QString setRun(const std::filesystem::path& run);
  [[nodiscard]] int viewCount() const { return static_cast<int>(views_.size()); }
  [[nodiscard]] int currentView() const { return current_; }
  void showView(int index);
  /// The fix: the map points behind the pixels of `rectangle` (image coordinates) of the current view get the
  /// current class and instance. Returns the points changed.
  std::size_t fixRectangle(const QRect& rectangle);
  [[nodiscard]] QLabel* image() const { return image_; }
  /// The masks of the current view as last propagated.
  [[nodiscard]] const annotation::ViewMasks* masks() const { return masks_.get(); }

 signals:
  void logLine(const QString& line);

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  void refresh();

  AnnotationSession* session_;
  std::function<bool()> ensureAnnotating_;
  std::filesystem::path run_;
  std::shared_ptr<const core::PointCloud> map_;
  core::PointLabels estimate_;  ///< the run's point estimate (until the session labels the map)
  std::vector<annotation::CapturedView> views_;
  std::vector<core::ImageRgb8> colors_;
  std::unique_ptr<annotation::MapPixelPicker> picker_;
  std::unique_ptr<annotation::ViewMasks> masks_;
  int current_ = -1;
  QLabel* image_ = nullptr;
  QLabel* caption_ = nullptr;
  QPushButton* previous_ = nullptr;
  QPushButton* next_ = nullptr;
  QRubberBand* band_ = nullptr;
  QPoint dragStart_;
  bool dragging_ = false;
};

}  // namespace pomeseg::widgets
