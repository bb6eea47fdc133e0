/// @brief ColorModelTrainer: learns a colour model from the labels being edited, on a worker thread, with progress.
#pragma once

#include "engine/core/point_cloud.h"
#include "engine/core/point_labels.h"

#include <QFutureWatcher>
#include <QObject>
#include <QString>

#include <filesystem>
#include <memory>
#include <stop_token>

namespace pomeseg::widgets {

/// What one training produced: the model file and how it does on the very labels it learned from.
struct ColorModelTraining {
  QString error;  ///< "" on success
  std::filesystem::path model;
  std::size_t fruitPoints = 0;  ///< labelled fruit points (of the fruit class)
  std::size_t otherPoints = 0;  ///< points of every other labelled class
  double fruitKept = 0.0;       ///< share of the fruit points the model keeps
  double otherKept = 0.0;       ///< share of the other labelled points it keeps
  double seconds = 0.0;
  core::PointLabels suggestions;  ///< per point: the fruit class where the model keeps it, else "background"
};

/// Trains perception::LearnedColorModel from a labelled cloud: fruit = points of `fruitClass`, background = points of
/// every other labelled class (unlabelled points count as neither), and writes it to `model`.
/// Threading: lives on the GUI thread; start() runs the work on QtConcurrent's pool and progress() / finished() are
/// delivered on the GUI thread. One training at a time; stop() asks it to end early (finished() still comes).
class ColorModelTrainer : public QObject {
  Q_OBJECT

 public:
  explicit ColorModelTrainer(QObject* parent = nullptr);
  ~ColorModelTrainer() override;

  /// Starts; false (nothing started) while one is running.
  bool start(std::shared_ptr<const core::PointCloud> cloud, core::PointLabels labels, core::ClassTable table,
             std::uint16_t fruitClass, std::filesystem::path model);
  void stop();
  [[nodiscard]] bool running() const { return watcher_.isRunning(); }
  /// Waits for a running training (tests, shutdown).
  void wait() { watcher_.waitForFinished(); }

 signals:
  void progress(double fraction, const QString& message);
  void finished(const pomeseg::widgets::ColorModelTraining& result);

 private:
  QFutureWatcher<ColorModelTraining> watcher_;
  std::stop_source stop_;
};

}  // namespace pomeseg::widgets
