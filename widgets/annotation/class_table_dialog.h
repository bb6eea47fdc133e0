/// @brief ClassTableDialog: edit the annotation class list (ids, names, colours, instance classes), load and save it as
/// JSON.
#pragma once

#include "engine/core/point_labels.h"

#include <QDialog>

class QLabel;
class QTableWidget;

namespace pomeseg::widgets {

/// The table's rows are the classes; OK is refused (the reason shown, the dialog stays open) for
/// a table with duplicate ids or names, an empty name, no id 0, or — when `inUse` is given —
/// without a class those labels use.
///
/// Threading: GUI thread only.
class ClassTableDialog : public QDialog {
  Q_OBJECT

 public:
  ClassTableDialog(const core::ClassTable& table, const core::PointLabels* inUse, QWidget* parent = nullptr);

  /// The edited table (valid after accept()).
  [[nodiscard]] core::ClassTable table() const;
  void setTable(const core::ClassTable& table);
  /// Adds a row with the smallest free id, a new name and a distinct colour.
  void addClass();
  /// Removes the row; false (and a message) for id 0 or a class the labels use.
  bool removeRow(int row);
  /// The problem accept() would refuse with ("" when none).
  [[nodiscard]] QString problem() const;
  void accept() override;
  [[nodiscard]] QTableWidget* tableWidget() const { return rows_; }

 private:
  void addRow(const core::ClassTable::Entry& entry);
  void setRowColor(int row, const QColor& color);

  QTableWidget* rows_;
  QLabel* message_;
  const core::PointLabels* inUse_;
};

}  // namespace pomeseg::widgets
