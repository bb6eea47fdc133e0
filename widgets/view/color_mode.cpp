#include "widgets/view/color_mode.h"

namespace pomeseg::widgets {

QString colorModeName(ColorMode mode) {
  switch (mode) {
    case ColorMode::Rgb:
      return QStringLiteral("rgb");
    case ColorMode::Height:
      return QStringLiteral("height");
    case ColorMode::Uniform:
      return QStringLiteral("uniform");
  }
  return QStringLiteral("rgb");
}

std::optional<ColorMode> colorModeFromName(const QString& name) {
  for (const ColorMode mode : {ColorMode::Rgb, ColorMode::Height, ColorMode::Uniform}) {
    if (name.compare(colorModeName(mode), Qt::CaseInsensitive) == 0) {
      return mode;
    }
  }
  return std::nullopt;
}

}  // namespace pomeseg::widgets
