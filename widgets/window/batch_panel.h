/// @brief BatchPanel: a batch folder's items in a table (status, figures, time) — File > Open Batch — from which any
/// item's run opens in the 3D view.
#pragma once

#include "engine/batch/batch_collect.h"

#include <QFutureWatcher>
#include <QString>
#include <QWidget>

#include <filesystem>
#include <vector>

class QLabel;
class QPushButton;
class QTableWidget;

namespace pomeseg::widgets {

/// What one read of a batch folder gives the table (made on a worker).
struct BatchTable {
  std::filesystem::path folder;
  std::vector<batch::ItemFigures> rows;
  QString error;  ///< when the folder could not be read
};

/// Threading: GUI thread only; the folder is read on a worker (QtConcurrent) so a batch of hundreds of items does
/// not block the window, and a newer read replaces an older one.
class BatchPanel : public QWidget {
  Q_OBJECT

 public:
  explicit BatchPanel(QWidget* parent = nullptr);
  ~BatchPanel() override;

  /// Reads `folder` (a `batch run` / `batch slurm` folder) in the background; loaded() or failed() follows.
  void load(const QString& folder);
  [[nodiscard]] QString folder() const { return QString::fromStdString(shown_.folder.string()); }
  [[nodiscard]] QTableWidget* table() const { return table_; }
  /// The shown rows (for tests and the status line).
  [[nodiscard]] const std::vector<batch::ItemFigures>& rows() const { return shown_.rows; }
  /// Asks for row `row`'s run to be opened (as a double-click): false when it has none (not done).
  bool openRow(int row);

 signals:
  void loaded(const QString& folder, int items);
  void failed(const QString& folder, const QString& message);
  /// The run folder of the item the user chose.
  void openRunRequested(const QString& runFolder, const QString& itemId);

 private:
  void show(BatchTable table);

  QLabel* summary_ = nullptr;
  QTableWidget* table_ = nullptr;
  QPushButton* refresh_ = nullptr;
  QPushButton* open_ = nullptr;
  QFutureWatcher<BatchTable> reader_;
  BatchTable shown_;
};

}  // namespace pomeseg::widgets
