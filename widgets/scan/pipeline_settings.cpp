#include "widgets/scan/pipeline_settings.h"

#include "engine/core/error.h"

#include <QDialogButtonBox>
#include <QFontDatabase>
#include <QLabel>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QVBoxLayout>

#include <nlohmann/json.hpp>

namespace pomeseg::widgets {

QString defaultPipelineSettingsJson() {
  return QString::fromStdString(scan::runConfigToJson().dump(2));
}

QString pipelineSettingsProblem(const QString& json) {
  try {
    (void)scan::runConfigFromText(json.toStdString(), "pipeline settings");
    return {};
  } catch (const core::InputError& e) {
    return QString::fromStdString(e.what());
  }
}

PipelineSettingsDialog::PipelineSettingsDialog(const QString& json, QWidget* parent) : QDialog(parent) {
  setWindowTitle(tr("Pipeline Settings"));
  setObjectName(QStringLiteral("PipelineSettingsDialog"));
  auto* layout = new QVBoxLayout(this);
  auto* help = new QLabel(tr("Every perception and segmentation parameter (as <tt>pomeseg-cli config</tt> prints them; "
                             "see docs/perception.md and docs/segmentation.md). The Scan panel's sweeps, chains, α and "
                             "minimum parts override the segmentation values here."),
                          this);
  help->setWordWrap(true);
  editor_ = new QPlainTextEdit(json.isEmpty() ? defaultPipelineSettingsJson() : json, this);
  editor_->setFont(QFontDatabase::systemFont(QFontDatabase::FixedFont));
  editor_->setMinimumSize(520, 420);
  error_ = new QLabel(this);
  error_->setWordWrap(true);
  error_->setStyleSheet(QStringLiteral("color: #c0392b;"));
  auto* buttons =
      new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel | QDialogButtonBox::RestoreDefaults, this);
  connect(buttons, &QDialogButtonBox::accepted, this, &PipelineSettingsDialog::accept);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  connect(buttons->button(QDialogButtonBox::RestoreDefaults), &QPushButton::clicked, this, [this] {
    editor_->setPlainText(defaultPipelineSettingsJson());
    error_->clear();
  });
  layout->addWidget(help);
  layout->addWidget(editor_);
  layout->addWidget(error_);
  layout->addWidget(buttons);
}

QString PipelineSettingsDialog::json() const {
  return editor_->toPlainText();
}

QString PipelineSettingsDialog::error() const {
  return error_->text();
}

void PipelineSettingsDialog::accept() {
  if (const QString problem = pipelineSettingsProblem(json()); !problem.isEmpty()) {
    error_->setText(problem);
    return;  // stay open: nothing is lost
  }
  error_->clear();
  QDialog::accept();
}

}  // namespace pomeseg::widgets
