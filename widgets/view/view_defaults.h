/// @brief ViewDefaults: the 3D view's defaults, read from the bundled default.json.
#pragma once

#include "widgets/view/color_mode.h"

#include <QColor>
#include <QString>

#include <cstddef>

namespace pomeseg::widgets {

struct ViewDefaults {
  double pointSize = 2.0;
  ColorMode colorMode = ColorMode::Rgb;
  std::size_t levelOfDetailPoints = 200'000;
  QColor backgroundTop{0x3d, 0x45, 0x4f};
  QColor backgroundBottom{0x1c, 0x1f, 0x24};
  QString problems;  ///< what was wrong with the file the defaults were read from ("" when nothing)
};

/// Registers the program's Qt resources (:/pomeseg/…: the icon, default.json), which live in this static library;
/// idempotent. loadViewDefaults calls it; so does anything else that reads a resource.
void registerResources();

/// Reads the "view" object of a pomeseg config file (a Qt resource path or a file). Missing or
/// malformed entries keep their built-in value; `problems` says what was wrong (it never fails).
[[nodiscard]] ViewDefaults loadViewDefaults(const QString& path = QStringLiteral(":/pomeseg/config/default.json"));

}  // namespace pomeseg::widgets
