#include "widgets/annotation/class_table_dialog.h"

#include "engine/core/error.h"
#include "engine/io/label_files.h"

#include <QColorDialog>
#include <QDialogButtonBox>
#include <QFileDialog>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QTableWidget>
#include <QVBoxLayout>

#include <set>

namespace pomeseg::widgets {
namespace {

enum Column { kId, kName, kColor, kThings, kColumns };

std::set<std::uint16_t> usedClasses(const core::PointLabels* labels) {
  std::set<std::uint16_t> used;
  if (labels != nullptr) {
    std::vector<char> seen(65536, 0);
    for (const std::uint16_t c : labels->classes) {
      seen[c] = 1;
    }
    for (std::size_t c = 0; c < seen.size(); ++c) {
      if (seen[c] != 0) {
        used.insert(static_cast<std::uint16_t>(c));
      }
    }
  }
  return used;
}

}  // namespace

ClassTableDialog::ClassTableDialog(const core::ClassTable& table, const core::PointLabels* inUse, QWidget* parent)
    : QDialog(parent), rows_(new QTableWidget(0, kColumns, this)), message_(new QLabel(this)), inUse_(inUse) {
  setWindowTitle(tr("Classes"));
  setObjectName(QStringLiteral("ClassTableDialog"));
  rows_->setHorizontalHeaderLabels({tr("Id"), tr("Name"), tr("Colour"), tr("Instances")});
  rows_->horizontalHeader()->setSectionResizeMode(kName, QHeaderView::Stretch);
  rows_->verticalHeader()->hide();
  connect(rows_, &QTableWidget::cellDoubleClicked, this, [this](int row, int column) {
    if (column == kColor) {
      const QColor chosen = QColorDialog::getColor(rows_->item(row, kColor)->background().color(), this);
      if (chosen.isValid()) {
        setRowColor(row, chosen);
      }
    }
  });
  auto* add = new QPushButton(tr("Add"), this);
  auto* remove = new QPushButton(tr("Remove"), this);
  auto* load = new QPushButton(tr("Load…"), this);
  auto* save = new QPushButton(tr("Save…"), this);
  connect(add, &QPushButton::clicked, this, &ClassTableDialog::addClass);
  connect(remove, &QPushButton::clicked, this, [this] { (void)removeRow(rows_->currentRow()); });
  connect(load, &QPushButton::clicked, this, [this] {
    const QString path =
        QFileDialog::getOpenFileName(this, tr("Load a class table"), QString(), tr("Class tables (*.json)"));
    if (path.isEmpty()) {
      return;
    }
    try {
      setTable(io::readClassTable(path.toStdString()));
      message_->setText(problem());
    } catch (const core::InputError& e) {
      message_->setText(QString::fromStdString(e.what()));
    }
  });
  connect(save, &QPushButton::clicked, this, [this] {
    if (const QString p = problem(); !p.isEmpty()) {
      message_->setText(p);
      return;
    }
    const QString path =
        QFileDialog::getSaveFileName(this, tr("Save the class table"), QString(), tr("Class tables (*.json)"));
    if (path.isEmpty()) {
      return;
    }
    try {
      io::writeClassTable(path.toStdString(), this->table());
    } catch (const core::InputError& e) {
      message_->setText(QString::fromStdString(e.what()));
    }
  });
  auto* buttons = new QHBoxLayout;
  for (QPushButton* b : {add, remove, load, save}) {
    b->setAutoDefault(false);
    buttons->addWidget(b);
  }
  buttons->addStretch(1);
  auto* box = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, this);
  connect(box, &QDialogButtonBox::accepted, this, &ClassTableDialog::accept);
  connect(box, &QDialogButtonBox::rejected, this, &ClassTableDialog::reject);
  message_->setObjectName(QStringLiteral("ClassTableMessage"));
  message_->setWordWrap(true);
  message_->setStyleSheet(QStringLiteral("color: #c0392b"));
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(new QLabel(tr("Double-click a colour to change it. Instances: the class's objects get instance ids "
                                  "(apples); otherwise it is stuff (leaves, branches)."),
                               this));
  layout->addWidget(rows_);
  layout->addLayout(buttons);
  layout->addWidget(message_);
  layout->addWidget(box);
  resize(520, 380);
  setTable(table);
}

void ClassTableDialog::setTable(const core::ClassTable& table) {
  rows_->setRowCount(0);
  for (const auto& e : table.entries) {
    addRow(e);
  }
}

void ClassTableDialog::addRow(const core::ClassTable::Entry& entry) {
  const int row = rows_->rowCount();
  rows_->insertRow(row);
  auto* id = new QTableWidgetItem;
  id->setData(Qt::EditRole, static_cast<int>(entry.id));
  rows_->setItem(row, kId, id);
  rows_->setItem(row, kName, new QTableWidgetItem(QString::fromStdString(entry.name)));
  auto* color = new QTableWidgetItem;
  color->setFlags(color->flags() & ~Qt::ItemIsEditable);
  rows_->setItem(row, kColor, color);
  setRowColor(row, QColor(entry.color.r, entry.color.g, entry.color.b));
  auto* things = new QTableWidgetItem;
  things->setFlags((things->flags() | Qt::ItemIsUserCheckable) & ~Qt::ItemIsEditable);
  things->setCheckState(entry.things ? Qt::Checked : Qt::Unchecked);
  rows_->setItem(row, kThings, things);
}

void ClassTableDialog::setRowColor(int row, const QColor& color) {
  QTableWidgetItem* item = rows_->item(row, kColor);
  item->setBackground(color);
  item->setText(color.name());
  item->setForeground(color.lightness() > 128 ? Qt::black : Qt::white);
}

core::ClassTable ClassTableDialog::table() const {
  core::ClassTable out;
  for (int row = 0; row < rows_->rowCount(); ++row) {
    core::ClassTable::Entry e;
    e.id = static_cast<std::uint16_t>(std::clamp(rows_->item(row, kId)->data(Qt::EditRole).toInt(), 0, 65535));
    e.name = rows_->item(row, kName)->text().trimmed().toStdString();
    const QColor c = rows_->item(row, kColor)->background().color();
    e.color = {static_cast<std::uint8_t>(c.red()), static_cast<std::uint8_t>(c.green()),
               static_cast<std::uint8_t>(c.blue())};
    e.things = rows_->item(row, kThings)->checkState() == Qt::Checked;
    out.entries.push_back(std::move(e));
  }
  return out;
}

void ClassTableDialog::addClass() {
  const core::ClassTable current = table();
  std::uint16_t id = 1;
  while (current.find(id) != nullptr) {
    ++id;
  }
  const QColor color = QColor::fromHsv((static_cast<int>(id) * 67) % 360, 200, 220);
  addRow({id,
          QStringLiteral("class %1").arg(id).toStdString(),
          {static_cast<std::uint8_t>(color.red()), static_cast<std::uint8_t>(color.green()),
           static_cast<std::uint8_t>(color.blue())},
          false});
  rows_->setCurrentCell(rows_->rowCount() - 1, kName);
}

bool ClassTableDialog::removeRow(int row) {
  if (row < 0 || row >= rows_->rowCount()) {
    return false;
  }
  const int id = rows_->item(row, kId)->data(Qt::EditRole).toInt();
  if (id == 0) {
    message_->setText(tr("Class 0 (unlabelled) cannot be removed."));
    return false;
  }
  if (usedClasses(inUse_).contains(static_cast<std::uint16_t>(id))) {
    message_->setText(tr("Class %1 labels points: relabel or erase them first.").arg(id));
    return false;
  }
  rows_->removeRow(row);
  message_->clear();
  return true;
}

QString ClassTableDialog::problem() const {
  const core::ClassTable t = table();
  if (const auto p = t.problem()) {
    return QString::fromStdString(*p);
  }
  for (const std::uint16_t used : usedClasses(inUse_)) {
    if (t.find(used) == nullptr) {
      return tr("class %1 labels points but is not in the list").arg(used);
    }
  }
  return {};
}

void ClassTableDialog::accept() {
  if (const QString p = problem(); !p.isEmpty()) {
    message_->setText(p);
    return;
  }
  QDialog::accept();
}

}  // namespace pomeseg::widgets
