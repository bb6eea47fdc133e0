/// @brief The label file dialogs' filters, suggested name and extension rule (Save Labels, Import Labels).
#pragma once

#include <QString>

class QWidget;

namespace pomeseg::widgets {

/// "Labelled PCD (*.pcd);;…" for saving (every format), or one "Labels (*.pcd *.ply *.label)" for importing.
[[nodiscard]] QString labelFileFilter(bool import);

/// The name Save Labels offers: beside the cloud file as "<stem>_labels.pcd" (never the cloud itself), or
/// "labels.pcd" in `lastDirectory` when there is no cloud file (a simulated scan).
[[nodiscard]] QString suggestedLabelPath(const QString& cloudFile, const QString& lastDirectory);

/// `chosen` with the extension of the format `selectedFilter` names (one entry of labelFileFilter(false)) when it has
/// no label extension of its own: "scan" with the SemanticKITTI filter becomes "scan.label". A name that already ends
/// in a label format's extension is kept (the user typed what they meant).
[[nodiscard]] QString labelPathForFilter(const QString& chosen, const QString& selectedFilter);

/// Asks where to save labels: starts at suggestedLabelPath, applies labelPathForFilter, and remembers the folder
/// (QSettings "files/labelDirectory"). Empty when cancelled. Threading: GUI thread.
[[nodiscard]] QString askLabelSavePath(QWidget* parent, const QString& cloudFile);

}  // namespace pomeseg::widgets
