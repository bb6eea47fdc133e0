/// @brief ScanSession: runs an active scan and its segmentation on a worker thread and reports views, moves, sweeps and
/// results to the GUI thread.
#pragma once

#include "engine/robot/sawyer.h"
#include "widgets/scan/scan_settings.h"
#include "widgets/scan/scan_updates.h"

#include <QObject>
#include <QString>

#include <condition_variable>
#include <filesystem>
#include <mutex>
#include <optional>
#include <thread>

namespace pomeseg::widgets {

/// Runs one scan at a time: the rig is opened, the views are scanned (each move previewed when asked), the map is
/// segmented and the outcome is made (ScanRun, in scan_session.cpp, holds these steps).
///
/// Threading: lives on the GUI thread; start() runs the work on a std::jthread, and every signal
/// is emitted on the GUI thread (results are posted with queued calls). pause() holds the scan
/// before its next view or the segmentation; stop() ends it (the arm is stopped) and failed() /
/// stopped() follows. Destroying the session stops and joins the worker. pauseMutex_ guards the
/// pause, stepping and preview state, which both threads touch.
class ScanSession : public QObject {
  Q_OBJECT

 public:
  explicit ScanSession(std::filesystem::path datasets, QObject* parent = nullptr);
  ~ScanSession() override;

  /// Starts a scan; false (and nothing happens) when one is already running.
  bool start(const ScanSettings& settings);
  void setPaused(bool paused);
  /// Runs until the next view is captured, then pauses (starting paused-stepping when idle is the
  /// supervisor's business: start() then nextView()).
  void nextView();
  /// Answers the preview the worker waits on (ignored when none waits).
  void decidePreview(bool execute);
  void stop();
  [[nodiscard]] bool isRunning() const { return running_; }
  [[nodiscard]] bool isPaused() const;

 signals:
  void stageChanged(const QString& stage, double fraction, const QString& message);
  void pausedChanged(bool paused);
  /// A planned move waits: executed on decidePreview(true), skipped on decidePreview(false).
  void previewReady(const pomeseg::widgets::MovePreviewUpdate& preview);
  /// The arm's joints while it moves (about 25 times a second during the scan's moves).
  void armMoved(const pomeseg::robot::JointVector& joints);
  void viewCaptured(const pomeseg::widgets::ViewUpdate& view);
  void sweepDone(const pomeseg::widgets::SweepUpdate& sweep);
  void finished(const pomeseg::widgets::ScanOutcome& outcome);
  void failed(const QString& message);
  void stopped();

 private:
  friend class ScanRun;  ///< the worker's steps: waits on the pause and preview state, posts signals
  void run(const ScanSettings& settings, const std::stop_token& stop);
  void waitWhilePaused(const std::stop_token& stop);
  /// After a view: pause here if nextView() asked for one view.
  void pauseIfStepping();
  [[nodiscard]] bool waitForDecision(const std::stop_token& stop);
  template <typename F>
  void post(F&& f);

  std::filesystem::path datasets_;
  std::jthread worker_;
  bool running_ = false;
  mutable std::mutex pauseMutex_;
  std::condition_variable_any pauseChanged_;
  bool paused_ = false;
  bool stepping_ = false;
  bool previewWaiting_ = false;
  std::optional<bool> decision_;  ///< the operator's answer to the waiting preview
};

}  // namespace pomeseg::widgets
