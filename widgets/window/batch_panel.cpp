#include "widgets/window/batch_panel.h"

#include "engine/batch/batch_folder.h"
#include "engine/batch/item_plan.h"
#include "engine/eval/plot.h"

#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QTableWidget>
#include <QVBoxLayout>
#include <QtConcurrent/QtConcurrent>

#include <cmath>
#include <map>

namespace pomeseg::widgets {
namespace {

BatchTable readBatchTable(const std::filesystem::path& folder) {
  BatchTable table;
  table.folder = folder;
  try {
    // Build and settings only: the inputs' checksums are for `batch status`, not for a table that should open fast.
    table.rows = batch::collectFigures(folder, batch::readBatchFolder(folder, false).items);
  } catch (const std::exception& e) {
    table.error = QString::fromUtf8(e.what());
  }
  return table;
}

QTableWidgetItem* numberItem(double value, int digits) {
  auto* item = new QTableWidgetItem(std::isfinite(value) ? QString::number(value, 'f', digits) : QString());
  item->setData(Qt::UserRole, value);
  item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
  return item;
}

}  // namespace

BatchPanel::BatchPanel(QWidget* parent) : QWidget(parent) {
  summary_ = new QLabel(tr("File > Open Batch… shows a batch folder's items"), this);
  summary_->setObjectName(QStringLiteral("BatchSummary"));
  summary_->setWordWrap(true);
  table_ = new QTableWidget(0, 8, this);
  table_->setObjectName(QStringLiteral("BatchTable"));
  table_->setHorizontalHeaderLabels({tr("Item"), tr("Status"), tr("Apples"), tr("F1"), tr("Diameter MAE (mm)"),
                                     tr("Mean entropy"), tr("Time (s)"), tr("Message")});
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  table_->setSelectionMode(QAbstractItemView::SingleSelection);
  table_->horizontalHeader()->setStretchLastSection(true);
  table_->verticalHeader()->hide();
  table_->horizontalHeader()->setSortIndicator(-1, Qt::AscendingOrder);  // manifest order until a header is clicked
  table_->setSortingEnabled(true);
  refresh_ = new QPushButton(tr("Refresh"), this);
  open_ = new QPushButton(tr("Open Run"), this);
  open_->setToolTip(tr("Show the selected item's run in the 3D view (double-click does the same)"));
  auto* buttons = new QHBoxLayout;
  buttons->addWidget(refresh_);
  buttons->addStretch();
  buttons->addWidget(open_);
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(summary_);
  layout->addWidget(table_, 1);
  layout->addLayout(buttons);

  connect(refresh_, &QPushButton::clicked, this, [this] {
    if (!shown_.folder.empty()) {
      load(folder());
    }
  });
  connect(open_, &QPushButton::clicked, this, [this] { openRow(table_->currentRow()); });
  connect(table_, &QTableWidget::cellDoubleClicked, this, [this](int row, int /*column*/) { openRow(row); });
  connect(&reader_, &QFutureWatcher<BatchTable>::finished, this, [this] { show(reader_.result()); });
}

BatchPanel::~BatchPanel() {
  reader_.waitForFinished();
}

void BatchPanel::load(const QString& folder) {
  summary_->setText(tr("Reading %1…").arg(folder));
  reader_.setFuture(QtConcurrent::run(readBatchTable, std::filesystem::path(folder.toStdString())));
}

void BatchPanel::show(BatchTable table) {
  const QString where = QString::fromStdString(table.folder.string());
  if (!table.error.isEmpty()) {
    summary_->setText(tr("%1: %2").arg(where, table.error));
    emit failed(where, table.error);
    return;
  }
  shown_ = std::move(table);
  std::map<std::string, int> counts;
  table_->setSortingEnabled(false);
  table_->setRowCount(static_cast<int>(shown_.rows.size()));
  for (int r = 0; r < static_cast<int>(shown_.rows.size()); ++r) {
    const batch::ItemFigures& row = shown_.rows[static_cast<std::size_t>(r)];
    ++counts[row.status];
    auto* id = new QTableWidgetItem(QString::fromStdString(row.id));
    id->setData(Qt::UserRole, r);  // the row in shown_, whatever the sorting
    table_->setItem(r, 0, id);
    auto* status = new QTableWidgetItem(QString::fromStdString(row.status));
    if (row.status == "failed" || row.status == "invalid") {
      status->setForeground(QColor(190, 30, 30));
    } else if (row.status == "stale") {
      status->setForeground(QColor(170, 110, 0));
    }
    table_->setItem(r, 1, status);
    table_->setItem(r, 2, numberItem(row.apples, 0));
    table_->setItem(r, 3, numberItem(row.f1, 3));
    table_->setItem(r, 4, numberItem(row.diameterMaeMm, 1));
    table_->setItem(r, 5, numberItem(row.meanPartEntropy, 3));
    table_->setItem(r, 6, numberItem(row.seconds, 1));
    table_->setItem(r, 7, new QTableWidgetItem(QString::fromStdString(row.error)));
  }
  table_->setSortingEnabled(true);
  table_->resizeColumnsToContents();
  QStringList parts;
  for (const auto& [status, n] : counts) {
    parts << QStringLiteral("%1 %2").arg(n).arg(QString::fromStdString(status));
  }
  summary_->setText(tr("%1 — %n item(s): %2", nullptr, static_cast<int>(shown_.rows.size()))
                        .arg(where, parts.join(QStringLiteral(", "))));
  emit loaded(where, static_cast<int>(shown_.rows.size()));
}

bool BatchPanel::openRow(int row) {
  if (row < 0 || row >= table_->rowCount() || table_->item(row, 0) == nullptr) {
    return false;
  }
  const auto index = static_cast<std::size_t>(table_->item(row, 0)->data(Qt::UserRole).toInt());
  if (index >= shown_.rows.size()) {
    return false;
  }
  const batch::ItemFigures& item = shown_.rows[index];
  const std::filesystem::path run = batch::itemFolder(shown_.folder, item.id) / batch::item_files::kRun;
  if (item.status != "done" && item.status != "stale") {
    summary_->setText(
        tr("%1 has no run to open (%2)").arg(QString::fromStdString(item.id), QString::fromStdString(item.status)));
    return false;
  }
  emit openRunRequested(QString::fromStdString(run.string()), QString::fromStdString(item.id));
  return true;
}

}  // namespace pomeseg::widgets
