/// @brief Background jobs that produce what the main window shows: a cloud file, or the simulated orchard.
#pragma once

#include "engine/core/point_cloud.h"
#include "engine/core/progress.h"
#include "widgets/view/color_mode.h"

#include <QList>
#include <QPair>
#include <QString>
#include <QStringList>

#include <cstdint>
#include <filesystem>
#include <memory>

namespace pomeseg::widgets {

/// The result of a job: a cloud ready to show, or an error message (one line, naming the file).
struct LoadedScene {
  std::shared_ptr<const core::PointCloud> cloud;
  UpAxis up = UpAxis::PlusZ;
  QString source;                       ///< file path, or "simulated trellis-demo (seed 1)"
  QString title;                        ///< for the window title
  QList<QPair<QString, QString>> info;  ///< rows for the Cloud panel
  QStringList warnings;
  QString error;
};

/// Reads a PCD/PLY file (runs on a worker thread; no Qt GUI objects touched).
[[nodiscard]] LoadedScene loadCloudFile(const QString& path);

struct DemoOptions {
  QString preset = QStringLiteral("trellis-demo");
  int views = 5;
  std::uint64_t seed = 1;
  double voxelSize = 0.003;  ///< m, for the merged map
};

/// Simulates a scan of a preset and runs the perception pipeline over it (views placed by the
/// arm's reported poses, refined by ICP, outliers removed): the registered map, with per-point
/// "label" and "view" fields. Worker thread.
[[nodiscard]] LoadedScene simulateDemo(const DemoOptions& options, const std::filesystem::path& datasets,
                                       const core::Progress& progress, const std::stop_token& stop);

}  // namespace pomeseg::widgets
