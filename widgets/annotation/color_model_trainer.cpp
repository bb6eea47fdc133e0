#include "widgets/annotation/color_model_trainer.h"

#include "engine/core/error.h"
#include "engine/core/progress.h"
#include "engine/perception/color_samples.h"
#include "engine/perception/learned_color_model.h"

#include <QMetaObject>
#include <QPointer>
#include <QtConcurrent/QtConcurrentRun>

#include <chrono>

namespace pomeseg::widgets {
namespace {

/// Forwards engine progress to the trainer's signal on the GUI thread (queued; never blocks the worker).
class QueuedProgress final : public core::ProgressSink {
 public:
  explicit QueuedProgress(ColorModelTrainer* target) : target_(target) {}
  void report(std::string_view /*stage*/, double fraction, std::string_view message) override {
    QMetaObject::invokeMethod(
        target_.data(),
        [target = target_, fraction, text = QString::fromUtf8(message.data(), static_cast<qsizetype>(message.size()))] {
          if (target) {
            emit target->progress(fraction, text);
          }
        },
        Qt::QueuedConnection);
  }

 private:
  QPointer<ColorModelTrainer> target_;
};

ColorModelTraining train(const core::PointCloud& cloud, const core::PointLabels& labels, const core::ClassTable& table,
                         std::uint16_t fruitClass, const std::filesystem::path& path, core::ProgressSink& sink,
                         const std::stop_token& stop) {
  ColorModelTraining r;
  r.model = path;
  const auto start = std::chrono::steady_clock::now();
  try {
    const perception::ColorSamples samples = perception::samplesFromLabelledCloud(cloud, labels, fruitClass);
    r.fruitPoints = samples.fruit.size();
    r.otherPoints = samples.background.size();
    const auto model =
        perception::LearnedColorModel::train(samples, {}, core::Progress(sink, "colour model", 0.0, 0.9), stop);
    std::filesystem::create_directories(path.parent_path());
    model.write(path);
    std::size_t fruitKept = 0;
    std::size_t otherKept = 0;
    const auto background =
        std::find_if(table.entries.begin(), table.entries.end(), [](const auto& e) { return e.name == "background"; });
    r.suggestions = core::PointLabels::unlabelled(cloud.size());
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      const bool kept = model.keeps(cloud.colors[i]);
      if (labels.classes[i] == fruitClass) {
        fruitKept += kept ? 1 : 0;
      } else if (labels.classes[i] != 0) {
        otherKept += kept ? 1 : 0;
      }
      if (kept) {
        r.suggestions.classes[i] = fruitClass;
      } else if (background != table.entries.end()) {
        r.suggestions.classes[i] = background->id;
      }
    }
    r.fruitKept = static_cast<double>(fruitKept) / static_cast<double>(std::max<std::size_t>(1, r.fruitPoints));
    r.otherKept = static_cast<double>(otherKept) / static_cast<double>(std::max<std::size_t>(1, r.otherPoints));
  } catch (const core::Cancelled&) {
    r.error = QObject::tr("training cancelled");
  } catch (const core::InputError& e) {
    r.error = QString::fromStdString(e.what());
  } catch (const std::exception& e) {
    r.error = QObject::tr("training failed: %1").arg(QString::fromStdString(e.what()));
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  sink.report("colour model", 1.0, r.error.isEmpty() ? "done" : r.error.toStdString());
  return r;
}

}  // namespace

ColorModelTrainer::ColorModelTrainer(QObject* parent) : QObject(parent) {
  connect(&watcher_, &QFutureWatcher<ColorModelTraining>::finished, this, [this] { emit finished(watcher_.result()); });
}

ColorModelTrainer::~ColorModelTrainer() {
  stop();
  watcher_.waitForFinished();
}

bool ColorModelTrainer::start(std::shared_ptr<const core::PointCloud> cloud, core::PointLabels labels,
                              core::ClassTable table, std::uint16_t fruitClass, std::filesystem::path model) {
  if (watcher_.isRunning()) {
    return false;
  }
  stop_ = std::stop_source();
  watcher_.setFuture(
      QtConcurrent::run([this, cloud = std::move(cloud), labels = std::move(labels), table = std::move(table),
                         fruitClass, model = std::move(model), token = stop_.get_token()] {
        QueuedProgress sink(this);
        return train(*cloud, labels, table, fruitClass, model, sink, token);
      }));
  return true;
}

void ColorModelTrainer::stop() {
  stop_.request_stop();
}

}  // namespace pomeseg::widgets
