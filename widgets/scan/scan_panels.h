/// @brief The scan supervision panels: scan control, planners per move, apples, the Gibbs chain plot and a colour bar
/// (the camera's images: camera_panel.h).
#pragma once

#include "engine/core/color_map.h"
#include "widgets/scan/camera_panel.h"
#include "widgets/scan/scan_session.h"

#include <QElapsedTimer>
#include <QWidget>

#include <Eigen/Core>

#include <map>
#include <vector>

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QProgressBar;
class QPushButton;
class QSpinBox;
class QTableWidget;
class QTimer;

namespace pomeseg::widgets {

/// What the 3D view shows after (or during) a scan.
enum class ScanDisplay { Map, Sample, Objects, Entropy };

/// Connect (simulator or armd), scan settings, Start / Pause / Stop, stage, progress, elapsed time.
/// Threading: GUI thread only (as every widget here).
class ScanPanel : public QWidget {
  Q_OBJECT

 public:
  explicit ScanPanel(QWidget* parent = nullptr);
  [[nodiscard]] ScanSettings settings() const;
  void setSettings(const ScanSettings& settings);
  void setRunning(bool running);
  void setStage(const QString& stage, double fraction, const QString& message);
  void setStatus(const QString& status, bool error = false);
  [[nodiscard]] ScanDisplay display() const;
  /// Selects what the view shows (displayChanged follows, as if the operator had picked it).
  void setDisplay(ScanDisplay display);
  [[nodiscard]] QPushButton* startButton() const { return start_; }
  [[nodiscard]] QPushButton* pauseButton() const { return pause_; }
  [[nodiscard]] QPushButton* stopButton() const { return stop_; }
  [[nodiscard]] QPushButton* nextViewButton() const { return next_; }
  [[nodiscard]] QPushButton* executeButton() const { return execute_; }
  [[nodiscard]] QPushButton* skipButton() const { return skip_; }
  /// Shows the Pause button's state without asking the session again (it paused itself).
  void setPaused(bool paused);
  /// The waiting move's description with Execute / Skip enabled; empty hides it.
  void setPreview(const QString& text, bool waitingForOperator = false);
  [[nodiscard]] QString previewText() const;
  [[nodiscard]] QString statusText() const;
  /// The pipeline settings document the next scan uses (empty: the defaults).
  void setPipelineJson(const QString& json) { pipelineJson_ = json; }

 signals:
  void startRequested(const pomeseg::widgets::ScanSettings& settings);
  void pauseToggled(bool paused);
  void stopRequested();
  void nextViewRequested(const pomeseg::widgets::ScanSettings& settings);
  void previewDecided(bool execute);
  void pipelineSettingsRequested();
  void displayChanged(pomeseg::widgets::ScanDisplay display);

 private:
  QComboBox* source_ = nullptr;
  QLineEdit* address_ = nullptr;
  QComboBox* camera_ = nullptr;
  QLineEdit* rosColor_ = nullptr;
  QLineEdit* rosDepth_ = nullptr;
  QLineEdit* rosInfo_ = nullptr;
  QDoubleSpinBox* rosDepthUnits_ = nullptr;
  QComboBox* preset_ = nullptr;
  QSpinBox* seed_ = nullptr;
  QSpinBox* views_ = nullptr;
  QComboBox* selection_ = nullptr;
  QComboBox* planner_ = nullptr;
  QComboBox* cameraProfile_ = nullptr;
  QLineEdit* mountFile_ = nullptr;
  QPushButton* chooseMount_ = nullptr;
  QSpinBox* sweeps_ = nullptr;
  QSpinBox* chains_ = nullptr;
  QDoubleSpinBox* alpha_ = nullptr;
  QSpinBox* minParts_ = nullptr;
  QComboBox* display_ = nullptr;
  QPushButton* start_ = nullptr;
  QPushButton* pause_ = nullptr;
  QPushButton* stop_ = nullptr;
  QPushButton* next_ = nullptr;
  QPushButton* execute_ = nullptr;
  QPushButton* skip_ = nullptr;
  QCheckBox* previewMoves_ = nullptr;
  QCheckBox* confirmMoves_ = nullptr;
  QCheckBox* realTimeArm_ = nullptr;
  QLabel* preview_ = nullptr;
  bool syncingPause_ = false;
  QPushButton* pipeline_ = nullptr;
  QString pipelineJson_;
  QLabel* stage_ = nullptr;
  QLabel* status_ = nullptr;
  QLabel* elapsed_ = nullptr;
  QProgressBar* progress_ = nullptr;
  QTimer* clock_ = nullptr;
  QElapsedTimer timer_;
};

/// One row per planner attempt of every move: view, planner, state (won / failed / cancelled), time, reason.
class PlannerTable : public QWidget {
  Q_OBJECT

 public:
  explicit PlannerTable(QWidget* parent = nullptr);
  void clear();
  void addMove(const ViewUpdate& view);
  [[nodiscard]] QTableWidget* table() const { return table_; }

 private:
  QTableWidget* table_ = nullptr;
};

/// The apples found: diameter with its 90 % interval, probability, parts, the share seen, centre spread; the columns
/// sort, Export CSV writes every figure. Selecting a row emits appleSelected (the view frames the apple among its
/// neighbours).
class ApplesTable : public QWidget {
  Q_OBJECT

 public:
  explicit ApplesTable(QWidget* parent = nullptr);
  void setApples(const std::vector<segmentation::AppleEstimate>& apples);
  [[nodiscard]] QTableWidget* table() const { return table_; }
  /// Writes the apples as CSV (atomically); an empty string, or the reason it could not.
  [[nodiscard]] QString writeCsv(const QString& path) const;

 signals:
  void appleSelected(const Eigen::Vector3d& centre, double radius);

 private:
  QTableWidget* table_ = nullptr;
  QPushButton* exportCsv_ = nullptr;
  std::vector<segmentation::AppleEstimate> apples_;
};

/// Log joint probability (top) and number of components (bottom) against sweep, one line per chain; the burn-in
/// sweeps shaded and marked.
class ChainPlot : public QWidget {
  Q_OBJECT

 public:
  explicit ChainPlot(QWidget* parent = nullptr);
  /// Forgets the sweeps (the burn-in stays until set again).
  void clear();
  /// Adds a sweep; one that knows its run's burn-in sets it.
  void addSweep(const SweepUpdate& sweep);
  /// Sweeps discarded before samples are kept (0: unknown, nothing marked).
  void setBurnIn(int sweeps);
  [[nodiscard]] int burnIn() const { return burnIn_; }
  [[nodiscard]] std::size_t samples() const;
  /// The posterior's number of fruit so far: mean ± standard deviation over every chain's sweeps after the burn-in
  /// (the second half while the burn-in is unknown or not yet over): "fruit 24.0 ± 1.3, 2 chain(s), sweeps 41–120"
  /// (it replaces the lower plot's title); empty before any sweep.
  [[nodiscard]] QString summary() const;
  [[nodiscard]] QSize sizeHint() const override { return {320, 220}; }

 protected:
  void paintEvent(QPaintEvent* event) override;

 private:
  struct Point {
    int sweep;
    double logJoint;
    int components;
  };
  [[nodiscard]] int lastSweep() const;  ///< the highest sweep of any chain, −1 before any
  std::map<int, std::vector<Point>> chains_;
  int burnIn_ = 0;
};

/// A horizontal colour scale with its end values, for scalar colourings.
class ColorBar : public QWidget {
  Q_OBJECT

 public:
  explicit ColorBar(QWidget* parent = nullptr);
  void setRange(const QString& title, double low, double high,
                core::ScalarPalette palette = core::ScalarPalette::Viridis);
  [[nodiscard]] QSize sizeHint() const override { return {260, 36}; }

 protected:
  void paintEvent(QPaintEvent* event) override;

 private:
  QString title_;
  double low_ = 0.0;
  double high_ = 1.0;
  core::ScalarPalette palette_ = core::ScalarPalette::Viridis;
};

}  // namespace pomeseg::widgets
