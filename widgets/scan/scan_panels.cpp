#include "widgets/scan/scan_panels.h"

#include "engine/core/camera_profile.h"
#include "engine/core/color_map.h"
#include "engine/io/atomic_file.h"
#include "engine/planning/planner.h"
#include "engine/sim/scene_spec.h"
#include "widgets/scan/palette_gradient.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QMessageBox>
#include <QPainter>
#include <QPainterPath>
#include <QProgressBar>
#include <QPushButton>
#include <QSpinBox>
#include <QStandardItemModel>
#include <QTableWidget>
#include <QTimer>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace pomeseg::widgets {
namespace {

QTableWidget* makeTable(const QStringList& headers, QWidget* parent) {
  auto* table = new QTableWidget(0, static_cast<int>(headers.size()), parent);
  table->setHorizontalHeaderLabels(headers);
  table->verticalHeader()->setVisible(false);
  table->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table->setSelectionBehavior(QAbstractItemView::SelectRows);
  table->setSelectionMode(QAbstractItemView::SingleSelection);
  table->horizontalHeader()->setStretchLastSection(true);
  return table;
}

/// Where an Apples row keeps the index of its apple (the rows sort; the apples do not).
constexpr int kAppleIndexRole = Qt::UserRole + 1;
constexpr QColor kBurnInShade(235, 235, 235);  // the sampler plot's burn-in sweeps

/// A table cell shown as text and sorted by a number.
class SortedItem : public QTableWidgetItem {
 public:
  SortedItem(const QString& text, double key) : QTableWidgetItem(text) { setData(Qt::UserRole, key); }
  bool operator<(const QTableWidgetItem& other) const override {
    return data(Qt::UserRole).toDouble() < other.data(Qt::UserRole).toDouble();
  }
};

/// "83.9–85.6", with a second decimal when one would hide the interval's width.
QString intervalText(double low, double high) {
  const int digits = high - low < 0.2 ? 2 : 1;
  return QStringLiteral("%1–%2").arg(low, 0, 'f', digits).arg(high, 0, 'f', digits);
}

void setRow(QTableWidget* table, int row, const QStringList& values) {
  for (int c = 0; c < values.size(); ++c) {
    table->setItem(row, c, new QTableWidgetItem(values[c]));
  }
}

}  // namespace

ScanPanel::ScanPanel(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  auto* form = new QFormLayout;
  source_ = new QComboBox(this);
  source_->addItems({tr("Simulator (in process)"), tr("pomeseg-armd")});
  address_ = new QLineEdit(QStringLiteral("127.0.0.1:47800"), this);
  address_->setEnabled(false);
  connect(source_, &QComboBox::currentIndexChanged, this, [this](int i) { address_->setEnabled(i == 1); });
  camera_ = new QComboBox(this);
  camera_->setObjectName(QStringLiteral("CameraSource"));
  camera_->addItems({tr("Simulated SR300"), tr("ROS topics (realsense2_camera)")});
  camera_->setToolTip(
      tr("ROS: colour, depth aligned to colour and CameraInfo (ROS_MASTER_URI); poses from the "
         "arm's /robot/joint_states — use with pomeseg-armd --backend ros"));
#if !defined(POMESEG_HAVE_ROS)
  if (auto* model = qobject_cast<QStandardItemModel*>(camera_->model()); model != nullptr) {
    model->item(1)->setEnabled(false);  // this build has no ROS
    model->item(1)->setToolTip(tr("This pomeseg was built without ROS"));
  }
#endif
  const ScanSettings defaults;
  rosColor_ = new QLineEdit(defaults.rosColor, this);
  rosDepth_ = new QLineEdit(defaults.rosDepth, this);
  rosInfo_ = new QLineEdit(defaults.rosInfo, this);
  rosDepthUnits_ = new QDoubleSpinBox(this);
  rosDepthUnits_->setDecimals(12);  // the SR300 unit 0.000124986647 exactly
  rosDepthUnits_->setRange(1e-7, 1.0);
  rosDepthUnits_->setSingleStep(0.0001);
  rosDepthUnits_->setValue(defaults.rosDepthUnits);
  rosDepthUnits_->setToolTip(
      tr("Metres per 16UC1 depth unit: 0.001 (mm) for realsense2_camera; the SR300's raw unit is 0.000124986647"));

  preset_ = new QComboBox(this);
  for (const std::string& name : sim::presetNames()) {
    preset_->addItem(QString::fromStdString(name));
  }
  seed_ = new QSpinBox(this);
  seed_->setRange(1, 1000000);
  views_ = new QSpinBox(this);
  views_->setRange(1, 50);
  views_->setValue(defaults.views);
  selection_ = new QComboBox(this);
  for (const planning::ViewSelection rule : planning::viewSelections()) {
    selection_->addItem(QString::fromLatin1(planning::viewSelectionName(rule)), static_cast<int>(rule));
  }
  planner_ = new QComboBox(this);
  for (const std::string& name : planning::plannerNames()) {
    planner_->addItem(QString::fromStdString(name));
  }
  planner_->setCurrentText(defaults.planner);
  cameraProfile_ = new QComboBox(this);
  cameraProfile_->setObjectName(QStringLiteral("CameraProfile"));
  cameraProfile_->addItem(tr("from the pipeline settings"), QString());
  for (const auto& p : core::cameraProfiles()) {
    cameraProfile_->addItem(QString::fromStdString(p.name), QString::fromStdString(p.name));
    cameraProfile_->setItemData(cameraProfile_->count() - 1,
                                QString::fromStdString(p.description + " — σ(z): " + p.noiseSource), Qt::ToolTipRole);
  }
  cameraProfile_->setToolTip(
      tr("The camera the frames come from: its range and depth noise set the processing "
         "defaults (voxels, supervoxel seeds, σ_n, registration distances, range limits); "
         "values in the pipeline settings still win"));
  mountFile_ = new QLineEdit(this);
  mountFile_->setObjectName(QStringLiteral("MountFile"));
  mountFile_->setPlaceholderText(tr("nominal bracket"));
  mountFile_->setClearButtonEnabled(true);
  mountFile_->setToolTip(
      tr("Where the camera sits on the hand: a mount file written by pomeseg-cli calibrate hand-eye "
         "(give pomeseg-armd the same file). Empty: the nominal bracket"));
  chooseMount_ = new QPushButton(tr("Choose…"), this);
  chooseMount_->setObjectName(QStringLiteral("ChooseMount"));
  connect(chooseMount_, &QPushButton::clicked, this, [this] {
    const QString file = QFileDialog::getOpenFileName(this, tr("Camera mount file"), mountFile_->text(),
                                                      tr("Mount files (*.json);;All files (*)"));
    if (!file.isEmpty()) {
      mountFile_->setText(file);
    }
  });
  auto* mountRow = new QHBoxLayout;
  mountRow->addWidget(mountFile_, 1);
  mountRow->addWidget(chooseMount_);
  sweeps_ = new QSpinBox(this);
  sweeps_->setObjectName(QStringLiteral("Sweeps"));
  sweeps_->setRange(10, 100000);
  sweeps_->setValue(defaults.sweeps);
  chains_ = new QSpinBox(this);
  chains_->setRange(1, 16);
  chains_->setValue(defaults.chains);
  alpha_ = new QDoubleSpinBox(this);
  alpha_->setRange(0.01, 100.0);
  alpha_->setDecimals(2);
  alpha_->setValue(defaults.alpha);
  minParts_ = new QSpinBox(this);
  minParts_->setRange(1, 100);
  minParts_->setValue(defaults.minPartsPerObject);
  display_ = new QComboBox(this);
  display_->setObjectName(QStringLiteral("ScanShow"));
  display_->addItems(
      {tr("Map (RGB)"), tr("Current sample"), tr("Objects (point estimate)"), tr("Association entropy")});
  connect(display_, &QComboBox::currentIndexChanged, this,
          [this](int i) { emit displayChanged(static_cast<ScanDisplay>(i)); });
  form->addRow(tr("Arm"), source_);
  form->addRow(tr("armd address"), address_);
  form->addRow(tr("Camera"), camera_);
  form->addRow(tr("Colour topic"), rosColor_);
  form->addRow(tr("Depth topic"), rosDepth_);
  form->addRow(tr("CameraInfo topic"), rosInfo_);
  form->addRow(tr("Depth units (m)"), rosDepthUnits_);
  // The topics only show with the ROS camera: the simulator's dock stays compact.
  const auto showRos = [this, form](int i) {
    for (QWidget* w : std::initializer_list<QWidget*>{rosColor_, rosDepth_, rosInfo_, rosDepthUnits_}) {
      form->setRowVisible(w, i == 1);
    }
  };
  connect(camera_, &QComboBox::currentIndexChanged, this, showRos);
  showRos(0);
  form->addRow(tr("Scene"), preset_);
  form->addRow(tr("Seed"), seed_);
  form->addRow(tr("Views"), views_);
  form->addRow(tr("Next view"), selection_);
  form->addRow(tr("Planner"), planner_);
  form->addRow(tr("Camera profile"), cameraProfile_);
  form->addRow(tr("Camera mount"), mountRow);
  form->addRow(tr("Sweeps"), sweeps_);
  form->addRow(tr("Chains"), chains_);
  form->addRow(tr("α (new fruit)"), alpha_);
  form->addRow(tr("Min parts / apple"), minParts_);
  form->addRow(tr("Show"), display_);
  layout->addLayout(form);
  previewMoves_ = new QCheckBox(tr("Preview moves"), this);
  previewMoves_->setToolTip(tr("Shows each planned move (a ghost arm along the path) before the arm follows it"));
  previewMoves_->setChecked(true);
  confirmMoves_ = new QCheckBox(tr("Confirm each move"), this);
  confirmMoves_->setToolTip(tr("Waits for Execute or Skip after the preview instead of moving at its end"));
  realTimeArm_ = new QCheckBox(tr("Real-time arm"), this);
  realTimeArm_->setToolTip(tr("The simulated arm moves at its real speed (off: as fast as the computer can)"));
  realTimeArm_->setChecked(true);
  connect(previewMoves_, &QCheckBox::toggled, confirmMoves_, &QWidget::setEnabled);
  layout->addWidget(previewMoves_);
  layout->addWidget(confirmMoves_);
  layout->addWidget(realTimeArm_);
  auto* buttons = new QHBoxLayout;
  start_ = new QPushButton(tr("Start scan"), this);
  pause_ = new QPushButton(tr("Pause"), this);
  pause_->setCheckable(true);
  stop_ = new QPushButton(tr("Stop"), this);
  stop_->setToolTip(tr("Stops the scan and the arm (Esc)"));
  next_ = new QPushButton(tr("Next view"), this);
  next_->setToolTip(tr("Captures one more view, then pauses (starts a scan when none runs) — Ctrl+N"));
  next_->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_N));
  buttons->addWidget(start_);
  buttons->addWidget(next_);
  buttons->addWidget(pause_);
  buttons->addWidget(stop_);
  layout->addLayout(buttons);
  preview_ = new QLabel(this);
  preview_->setWordWrap(true);
  preview_->hide();
  auto* previewButtons = new QHBoxLayout;
  execute_ = new QPushButton(tr("Execute move"), this);
  execute_->setToolTip(tr("Moves the arm along the previewed path — Ctrl+Return"));
  execute_->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_Return));
  skip_ = new QPushButton(tr("Skip"), this);
  skip_->setToolTip(tr("Rejects this move; the next best viewpoint is planned — Ctrl+K"));
  skip_->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_K));
  previewButtons->addWidget(execute_);
  previewButtons->addWidget(skip_);
  layout->addWidget(preview_);
  layout->addLayout(previewButtons);
  connect(execute_, &QPushButton::clicked, this, [this] { emit previewDecided(true); });
  connect(skip_, &QPushButton::clicked, this, [this] { emit previewDecided(false); });
  connect(next_, &QPushButton::clicked, this, [this] { emit nextViewRequested(settings()); });
  pipeline_ = new QPushButton(tr("Pipeline settings…"), this);
  pipeline_->setToolTip(tr("Every perception and segmentation parameter"));
  connect(pipeline_, &QPushButton::clicked, this, &ScanPanel::pipelineSettingsRequested);
  layout->addWidget(pipeline_);
  stage_ = new QLabel(tr("Ready to scan"), this);
  stage_->setWordWrap(true);
  progress_ = new QProgressBar(this);
  progress_->setRange(0, 1000);
  elapsed_ = new QLabel(this);
  status_ = new QLabel(this);
  status_->setWordWrap(true);
  layout->addWidget(stage_);
  layout->addWidget(progress_);
  layout->addWidget(elapsed_);
  layout->addWidget(status_);
  layout->addStretch(1);
  clock_ = new QTimer(this);
  clock_->setInterval(200);
  connect(clock_, &QTimer::timeout, this,
          [this] { elapsed_->setText(tr("Elapsed %1 s").arg(timer_.elapsed() / 1000.0, 0, 'f', 1)); });
  connect(start_, &QPushButton::clicked, this, [this] { emit startRequested(settings()); });
  connect(pause_, &QPushButton::toggled, this, [this](bool on) {
    pause_->setText(on ? tr("Resume") : tr("Pause"));
    if (!syncingPause_) {
      emit pauseToggled(on);
    }
  });
  connect(stop_, &QPushButton::clicked, this, &ScanPanel::stopRequested);
  setRunning(false);
}

ScanSettings ScanPanel::settings() const {
  ScanSettings s;
  s.preset = preset_->currentText();
  s.seed = static_cast<std::uint64_t>(seed_->value());
  s.views = views_->value();
  s.selection = static_cast<planning::ViewSelection>(selection_->currentData().toInt());
  s.planner = planner_->currentText();
  s.cameraProfile = cameraProfile_->currentData().toString();
  s.armd = source_->currentIndex() == 1 ? address_->text().trimmed() : QString();
  s.sweeps = sweeps_->value();
  s.chains = chains_->value();
  s.alpha = alpha_->value();
  s.minPartsPerObject = minParts_->value();
  s.pipelineJson = pipelineJson_;
  s.previewMoves = previewMoves_->isChecked();
  s.confirmMoves = confirmMoves_->isChecked();
  s.realTimeArm = realTimeArm_->isChecked();
  s.camera = camera_->currentIndex() == 1 ? CameraChoice::Ros : CameraChoice::Simulated;
  s.rosColor = rosColor_->text().trimmed();
  s.rosDepth = rosDepth_->text().trimmed();
  s.rosInfo = rosInfo_->text().trimmed();
  s.rosDepthUnits = rosDepthUnits_->value();
  s.mountFile = mountFile_->text().trimmed();
  return s;
}

void ScanPanel::setPaused(bool paused) {
  syncingPause_ = true;
  pause_->setChecked(paused);
  syncingPause_ = false;
}

void ScanPanel::setPreview(const QString& text, bool waitingForOperator) {
  preview_->setText(text);
  preview_->setVisible(!text.isEmpty());
  execute_->setEnabled(!text.isEmpty());
  skip_->setEnabled(!text.isEmpty());
  execute_->setDefault(waitingForOperator);
}

void ScanPanel::setSettings(const ScanSettings& s) {
  if (preset_->findText(s.preset) < 0) {
    preset_->addItem(s.preset);  // a scene file (pomeseg --scene FILE) joins the presets
  }
  preset_->setCurrentText(s.preset);
  seed_->setValue(static_cast<int>(s.seed));
  views_->setValue(s.views);
  selection_->setCurrentIndex(std::max(0, selection_->findData(static_cast<int>(s.selection))));
  planner_->setCurrentText(s.planner);
  if (const int i = cameraProfile_->findData(s.cameraProfile); i >= 0) {
    cameraProfile_->setCurrentIndex(i);
  }
  source_->setCurrentIndex(s.armd.isEmpty() ? 0 : 1);
  camera_->setCurrentIndex(s.camera == CameraChoice::Ros ? 1 : 0);
  rosColor_->setText(s.rosColor);
  rosDepth_->setText(s.rosDepth);
  rosInfo_->setText(s.rosInfo);
  rosDepthUnits_->setValue(s.rosDepthUnits);
  mountFile_->setText(s.mountFile);
  if (!s.armd.isEmpty()) {
    address_->setText(s.armd);
  }
  sweeps_->setValue(s.sweeps);
  chains_->setValue(s.chains);
  alpha_->setValue(s.alpha);
  minParts_->setValue(s.minPartsPerObject);
  pipelineJson_ = s.pipelineJson;
  previewMoves_->setChecked(s.previewMoves);
  confirmMoves_->setChecked(s.confirmMoves);
  confirmMoves_->setEnabled(s.previewMoves);
  realTimeArm_->setChecked(s.realTimeArm);
}

void ScanPanel::setRunning(bool running) {
  start_->setEnabled(!running);
  pause_->setEnabled(running);
  stop_->setEnabled(running);
  if (!running) {
    setPaused(false);
    setPreview({});
    clock_->stop();
  } else {
    timer_.start();
    clock_->start();
    progress_->setValue(0);
    setStatus({});
  }
  for (QWidget* w : std::initializer_list<QWidget*>{pipeline_, source_, preset_, seed_, views_, selection_, planner_,
                                                    cameraProfile_, mountFile_, chooseMount_, sweeps_, chains_, alpha_,
                                                    minParts_, previewMoves_, realTimeArm_}) {
    w->setEnabled(!running);
  }
  address_->setEnabled(!running && source_->currentIndex() == 1);
}

void ScanPanel::setStage(const QString& stage, double fraction, const QString& message) {
  stage_->setText(message.isEmpty() ? stage : stage + QStringLiteral(": ") + message);
  if (fraction >= 0.0) {
    progress_->setValue(static_cast<int>(std::lround(std::clamp(fraction, 0.0, 1.0) * 1000)));
  }
}

void ScanPanel::setStatus(const QString& status, bool error) {
  status_->setText(status);
  status_->setStyleSheet(error ? QStringLiteral("color: #c0392b; font-weight: bold;") : QString());
}

QString ScanPanel::statusText() const {
  return status_->text();
}

QString ScanPanel::previewText() const {
  return preview_->isVisible() || !preview_->text().isEmpty() ? preview_->text() : QString();
}

ScanDisplay ScanPanel::display() const {
  return static_cast<ScanDisplay>(display_->currentIndex());
}

void ScanPanel::setDisplay(ScanDisplay display) {
  display_->setCurrentIndex(static_cast<int>(display));
}

PlannerTable::PlannerTable(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  table_ = makeTable({tr("View"), tr("Planner"), tr("State"), tr("Time (s)"), tr("Reason")}, this);
  layout->addWidget(table_);
}

void PlannerTable::clear() {
  table_->setRowCount(0);
}

void PlannerTable::addMove(const ViewUpdate& view) {
  if (view.move.stage.empty()) {
    return;
  }
  const QString index = view.index >= 0 ? QString::number(view.index + 1) : tr("start");
  for (const auto& a : view.move.attempts) {
    const bool won = view.move.success && a.success && a.planner == view.move.planner;
    const QString state = won           ? tr("won")
                          : a.cancelled ? tr("cancelled")
                          : a.success   ? tr("valid (late)")
                                        : tr("failed");
    const int row = table_->rowCount();
    table_->insertRow(row);
    setRow(table_, row,
           {index, QString::fromStdString(a.planner), state, QString::number(a.seconds, 'f', 3),
            QString::fromStdString(a.reason)});
    if (!a.success && !a.cancelled) {
      table_->item(row, 2)->setForeground(QColor(192, 57, 43));
    }
  }
  const int row = table_->rowCount();
  table_->insertRow(row);
  setRow(table_, row,
         {index, QString::fromStdString(view.move.planner), view.move.success ? tr("moved") : tr("move failed"),
          QString::number(view.move.planMs / 1000.0, 'f', 3),
          view.move.success ? tr("%1 s of motion, %2 of %3 candidates reachable")
                                  .arg(view.move.trajectoryDuration, 0, 'f', 2)
                                  .arg(view.reachable)
                                  .arg(view.candidates)
                            : QString::fromStdString(view.move.stage + ": " + view.move.reason)});
  table_->scrollToBottom();
}

ApplesTable::ApplesTable(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  table_ = makeTable(
      {tr("Apple"), tr("⌀ mm"), tr("90 % ⌀ mm"), tr("P(apple)"), tr("Parts"), tr("Seen"), tr("Centre ± mm")}, this);
  table_->setObjectName(QStringLiteral("ApplesGrid"));
  table_->setToolTip(
      tr("⌀: the diameter, twice the posterior median radius, with its 90 % credible interval; P(apple): the share of "
         "samples in which the fruit exists; Seen: the share of the sphere its parts cover; centre ±: the posterior "
         "standard deviation of the centre (the largest axis). Click a header to sort; Export CSV writes every "
         "figure at full precision."));
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  table_->horizontalHeader()->setStretchLastSection(false);
  table_->horizontalHeader()->setSortIndicator(0, Qt::AscendingOrder);  // by id until the user picks a column
  table_->setSortingEnabled(true);
  layout->addWidget(table_);
  exportCsv_ = new QPushButton(tr("Export CSV…"), this);
  exportCsv_->setObjectName(QStringLiteral("ExportApplesCsv"));
  exportCsv_->setEnabled(false);
  exportCsv_->setToolTip(tr("Every apple with its centre, diameter and intervals, probability, parts and seen share"));
  layout->addWidget(exportCsv_, 0, Qt::AlignRight);
  connect(exportCsv_, &QPushButton::clicked, this, [this] {
    const QString path =
        QFileDialog::getSaveFileName(this, tr("Export apples"), QStringLiteral("apples.csv"), tr("CSV (*.csv)"));
    if (path.isEmpty()) {
      return;
    }
    if (const QString error =
            writeCsv(path.endsWith(QStringLiteral(".csv"), Qt::CaseInsensitive) ? path : path + QStringLiteral(".csv"));
        !error.isEmpty()) {
      QMessageBox::warning(this, tr("Export apples"), error);
    }
  });
  connect(table_, &QTableWidget::currentCellChanged, this, [this](int row) {
    const QTableWidgetItem* item = row >= 0 ? table_->item(row, 0) : nullptr;
    if (item == nullptr) {
      return;
    }
    const auto index = static_cast<std::size_t>(item->data(kAppleIndexRole).toInt());
    if (index < apples_.size()) {
      emit appleSelected(apples_[index].centre, apples_[index].radius);
    }
  });
}

void ApplesTable::setApples(const std::vector<segmentation::AppleEstimate>& apples) {
  apples_ = apples;
  table_->setSortingEnabled(false);  // rows are filled in order, then sorted by the header the user chose
  table_->setRowCount(0);
  for (std::size_t i = 0; i < apples.size(); ++i) {
    const auto& a = apples[i];
    const int row = table_->rowCount();
    table_->insertRow(row);
    const auto cell = [&](int column, const QString& text, double sortKey) {
      auto* item = new SortedItem(text, sortKey);
      item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
      table_->setItem(row, column, item);
      return item;
    };
    cell(0, QString::number(a.id), a.id)->setData(kAppleIndexRole, static_cast<int>(i));
    cell(1, QString::number(a.radius * 2000, 'f', 1), a.radius);
    cell(2, intervalText(a.radiusLow * 2000, a.radiusHigh * 2000), a.radiusHigh - a.radiusLow);
    cell(3, QString::number(a.probability, 'f', 3), a.probability);
    cell(4, QString::number(a.parts), a.parts);
    cell(5, QStringLiteral("%1 %").arg(std::lround(100.0 * a.seenFraction)), a.seenFraction);
    cell(6, QString::number(a.centreStd.maxCoeff() * 1000, 'f', 1), a.centreStd.maxCoeff());
  }
  // Refit shapes give the spread over the assignments, not a credible interval (on a stable assignment, a point):
  // the column says which it shows.
  const bool credible = std::all_of(apples.begin(), apples.end(), [](const segmentation::AppleEstimate& a) {
    return a.intervals == segmentation::IntervalKind::Posterior;
  });
  auto* header = table_->horizontalHeaderItem(2);
  header->setText(credible ? tr("90 % ⌀ mm") : tr("⌀ spread mm"));
  header->setToolTip(credible ? tr("The diameter's 90 % credible interval (the shapes are in the posterior)")
                              : tr("Not a credible interval: the spread of the diameter over the assignments only "
                                   "(refit shapes, or none for the baseline). segmentation.shapes = \"sampled\" "
                                   "gives the posterior's interval."));
  table_->setSortingEnabled(true);
  exportCsv_->setEnabled(!apples.empty());
}

QString ApplesTable::writeCsv(const QString& path) const {
  std::ostringstream csv;
  csv.precision(9);
  csv << "id,x_m,y_m,z_m,diameter_mm,diameter_low_mm,diameter_high_mm,diameter_q25_mm,diameter_q75_mm,"
         "center_std_x_mm,center_std_y_mm,center_std_z_mm,probability,parts,seen_fraction,fit_rms_mm,"
         "normal_agreement,intervals\n";
  for (const auto& a : apples_) {
    csv << a.id << ',' << a.centre.x() << ',' << a.centre.y() << ',' << a.centre.z() << ',' << 2000.0 * a.radius << ','
        << 2000.0 * a.radiusLow << ',' << 2000.0 * a.radiusHigh << ',' << 2000.0 * a.radiusQ25 << ','
        << 2000.0 * a.radiusQ75 << ',' << 1000.0 * a.centreStd.x() << ',' << 1000.0 * a.centreStd.y() << ','
        << 1000.0 * a.centreStd.z() << ',' << a.probability << ',' << a.parts << ',' << a.seenFraction << ','
        << 1000.0 * a.fitRms << ',' << a.normalAgreement << ',' << segmentation::intervalKindName(a.intervals) << '\n';
  }
  try {
    io::writeTextFile(path.toStdString(), csv.str());
  } catch (const std::exception& e) {
    return QString::fromStdString(e.what());
  }
  return {};
}

ChainPlot::ChainPlot(QWidget* parent) : QWidget(parent) {
  setMinimumSize(220, 160);
}

void ChainPlot::clear() {
  chains_.clear();
  update();
}

void ChainPlot::addSweep(const SweepUpdate& sweep) {
  if (sweep.burnIn > 0) {
    burnIn_ = sweep.burnIn;
  }
  chains_[sweep.chain].push_back({sweep.sweep, sweep.logJoint, sweep.components});
  update();
}

void ChainPlot::setBurnIn(int sweeps) {
  burnIn_ = std::max(0, sweeps);
  update();
}

int ChainPlot::lastSweep() const {
  int last = -1;
  for (const auto& [chain, points] : chains_) {
    for (const auto& p : points) {
      last = std::max(last, p.sweep);
    }
  }
  return last;
}

std::size_t ChainPlot::samples() const {
  std::size_t n = 0;
  for (const auto& [chain, points] : chains_) {
    n += points.size();
  }
  return n;
}

QString ChainPlot::summary() const {
  const int last = lastSweep();
  if (last < 0) {
    return {};
  }
  const int from = burnIn_ > 0 && last >= burnIn_ ? burnIn_ : last / 2;
  double sum = 0.0;
  double squares = 0.0;
  double n = 0.0;
  for (const auto& [chain, points] : chains_) {
    for (const auto& p : points) {
      if (p.sweep >= from) {
        sum += p.components;
        squares += static_cast<double>(p.components) * p.components;
        n += 1.0;
      }
    }
  }
  const double mean = sum / n;
  const double sd = std::sqrt(std::max(0.0, squares / n - mean * mean));
  return tr("fruit %1 ± %2, %n chain(s), sweeps %3–%4", nullptr, static_cast<int>(chains_.size()))
      .arg(mean, 0, 'f', 1)
      .arg(sd, 0, 'f', 1)
      .arg(from + 1)
      .arg(last + 1);
}

void ChainPlot::paintEvent(QPaintEvent* /*event*/) {
  QPainter painter(this);
  painter.setRenderHint(QPainter::Antialiasing);
  painter.fillRect(rect(), Qt::white);
  const QRect top(40, 16, width() - 50, height() / 2 - 30);
  const QRect bottom(40, height() / 2 + 14, width() - 50, height() / 2 - 30);
  painter.setPen(Qt::black);
  painter.drawText(QRect(0, 0, width(), 14), Qt::AlignCenter, tr("log joint probability vs sweep"));
  painter.drawText(QRect(0, height() / 2, width(), 14), Qt::AlignCenter, tr("components vs sweep"));
  painter.setPen(QColor(200, 200, 200));
  painter.drawRect(top);
  painter.drawRect(bottom);
  if (chains_.empty()) {
    painter.setPen(Qt::gray);
    painter.drawText(top, Qt::AlignCenter, tr("waiting for the sampler"));
    return;
  }
  int maxSweep = 1;
  double lo = 1e300;
  double hi = -1e300;
  int maxComponents = 1;
  for (const auto& [chain, points] : chains_) {
    for (const auto& p : points) {
      maxSweep = std::max(maxSweep, p.sweep);
      lo = std::min(lo, p.logJoint);
      hi = std::max(hi, p.logJoint);
      maxComponents = std::max(maxComponents, p.components);
    }
  }
  if (hi - lo < 1e-9) {
    hi = lo + 1.0;
  }
  // The burn-in: shaded in both plots up to its last sweep, with a dashed end line and its name.
  if (burnIn_ > 0) {
    const double end = std::min(1.0, static_cast<double>(burnIn_) / maxSweep);
    const QString name = tr("burn-in");
    for (const QRect& plot : {top, bottom}) {
      const int x = plot.left() + static_cast<int>(std::lround(plot.width() * end));
      painter.fillRect(QRect(plot.left() + 1, plot.top() + 1, x - plot.left() - 1, plot.height() - 1), kBurnInShade);
      painter.setPen(QPen(QColor(120, 120, 120), 1.0, Qt::DashLine));
      painter.drawLine(x, plot.top(), x, plot.bottom());
    }
    painter.setPen(QColor(90, 90, 90));
    const int x = bottom.left() + static_cast<int>(std::lround(bottom.width() * end));
    const int textWidth = painter.fontMetrics().horizontalAdvance(name);
    painter.drawText(QRect(std::max(bottom.left() + 2, x - textWidth - 4), bottom.top() + 2, textWidth + 2, 14),
                     Qt::AlignRight | Qt::AlignVCenter, name);
  }
  painter.setPen(Qt::black);
  painter.drawText(QRect(0, top.top(), 38, 14), Qt::AlignRight, QString::number(hi, 'g', 4));
  painter.drawText(QRect(0, top.bottom() - 14, 38, 14), Qt::AlignRight, QString::number(lo, 'g', 4));
  painter.drawText(QRect(0, bottom.top(), 38, 14), Qt::AlignRight, QString::number(maxComponents));
  painter.drawText(QRect(0, bottom.bottom() - 14, 38, 14), Qt::AlignRight, QStringLiteral("0"));
  for (const auto& [chain, points] : chains_) {
    const core::Rgb8 c = core::categoricalColor(chain);
    painter.setPen(QPen(QColor(c.r, c.g, c.b), 1.5));
    QPainterPath joint;
    QPainterPath components;
    for (std::size_t i = 0; i < points.size(); ++i) {
      const double x = top.left() + top.width() * static_cast<double>(points[i].sweep) / maxSweep;
      const double yJ = top.bottom() - top.height() * (points[i].logJoint - lo) / (hi - lo);
      const double yC = bottom.bottom() - bottom.height() * static_cast<double>(points[i].components) / maxComponents;
      if (i == 0) {
        joint.moveTo(x, yJ);
        components.moveTo(x, yC);
      } else {
        joint.lineTo(x, yJ);
        components.lineTo(x, yC);
      }
    }
    painter.drawPath(joint);
    painter.drawPath(components);
  }
  // The sweep axis (ticks at 0, half and the last sweep), the chains' legend and the posterior's fruit count.
  painter.setPen(Qt::black);
  for (const int tick : {0, maxSweep / 2, maxSweep}) {
    const int x = bottom.left() + static_cast<int>(bottom.width() * static_cast<double>(tick) / maxSweep);
    painter.drawLine(x, bottom.bottom(), x, bottom.bottom() + 4);
    painter.drawText(QRect(x - 30, bottom.bottom() + 4, 60, 14), Qt::AlignHCenter, QString::number(tick + 1));
  }
  int legendX = top.left() + 6;
  int legendWidth = 0;
  for (const auto& [chain, points] : chains_) {
    legendWidth += 32 + painter.fontMetrics().horizontalAdvance(tr("chain %1").arg(chain + 1));
  }
  painter.fillRect(QRect(top.left() + 2, top.top() + 2, legendWidth, 15), QColor(255, 255, 255, 215));
  for (const auto& [chain, points] : chains_) {
    const core::Rgb8 c = core::categoricalColor(chain);
    painter.setPen(QPen(QColor(c.r, c.g, c.b), 3.0));
    painter.drawLine(legendX, top.top() + 9, legendX + 16, top.top() + 9);
    painter.setPen(Qt::black);
    const QString name = tr("chain %1").arg(chain + 1);
    painter.drawText(QRect(legendX + 20, top.top() + 2, 70, 14), Qt::AlignLeft | Qt::AlignVCenter, name);
    legendX += 24 + painter.fontMetrics().horizontalAdvance(name) + 8;
  }
  // The posterior's fruit count in place of the lower plot's title, where no trace runs.
  painter.fillRect(QRect(0, height() / 2, width(), 14), Qt::white);
  painter.drawText(QRect(0, height() / 2, width(), 14), Qt::AlignCenter, summary());
}

ColorBar::ColorBar(QWidget* parent) : QWidget(parent) {
  setMinimumHeight(34);
}

void ColorBar::setRange(const QString& title, double low, double high, core::ScalarPalette palette) {
  title_ = title;
  low_ = low;
  high_ = high;
  palette_ = palette;
  update();
}

void ColorBar::paintEvent(QPaintEvent* /*event*/) {
  QPainter painter(this);
  painter.fillRect(rect(), palette().window());
  const QRect bar(60, 4, std::max(10, width() - 120), 14);
  paintPaletteGradient(painter, bar, palette_);
  painter.setPen(palette().windowText().color());
  painter.drawText(QRect(0, bar.top(), 56, bar.height()), Qt::AlignRight | Qt::AlignVCenter,
                   QString::number(low_, 'g', 3));
  painter.drawText(QRect(bar.right() + 4, bar.top(), 56, bar.height()), Qt::AlignLeft | Qt::AlignVCenter,
                   QString::number(high_, 'g', 3));
  painter.drawText(QRect(0, bar.bottom() + 1, width(), 16), Qt::AlignCenter, title_);
}

}  // namespace pomeseg::widgets
