/// @brief Pipeline settings: every perception and segmentation parameter as one JSON document (as `pomeseg-cli
/// config`), validated, and its editor dialog.
#pragma once

#include "engine/scan/run_config.h"

#include <QDialog>
#include <QString>

class QLabel;
class QPlainTextEdit;

namespace pomeseg::widgets {

/// The run configuration the dialog edits (one parser for GUI and CLI: engine/scan/run_config).
using PipelineSettings = scan::RunConfig;

/// The defaults as the JSON the editor starts from (2-space indented).
[[nodiscard]] QString defaultPipelineSettingsJson();
/// What is wrong with the document (one line naming the field: an unknown key, a bad value, not JSON), "" when it is a
/// valid run configuration (scan::runConfigFromText reads it).
[[nodiscard]] QString pipelineSettingsProblem(const QString& json);

/// A JSON editor with validation; accepted only when the document parses.
/// Threading: GUI thread only.
class PipelineSettingsDialog : public QDialog {
  Q_OBJECT

 public:
  explicit PipelineSettingsDialog(const QString& json, QWidget* parent = nullptr);
  [[nodiscard]] QString json() const;
  [[nodiscard]] QString error() const;
  void accept() override;

 private:
  QPlainTextEdit* editor_ = nullptr;
  QLabel* error_ = nullptr;
};

}  // namespace pomeseg::widgets
