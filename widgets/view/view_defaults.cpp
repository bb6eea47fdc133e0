#include "widgets/view/view_defaults.h"

#include <QFile>
#include <QJsonDocument>
#include <QJsonObject>

// Q_INIT_RESOURCE must be used outside any namespace.
static void initPomesegResources() {
  Q_INIT_RESOURCE(pomeseg);
}

namespace pomeseg::widgets {

void registerResources() {
  static const bool done = [] {
    initPomesegResources();
    return true;
  }();
  (void)done;
}

ViewDefaults loadViewDefaults(const QString& path) {
  registerResources();
  ViewDefaults defaults;
  QStringList problems;
  QFile file(path);
  if (!file.open(QIODevice::ReadOnly)) {
    problems << QStringLiteral("%1: cannot open").arg(path);
  } else {
    QJsonParseError parseError;
    const QJsonDocument doc = QJsonDocument::fromJson(file.read(1 << 20), &parseError);
    if (!doc.isObject()) {
      problems << QStringLiteral("%1: %2").arg(path, parseError.errorString());
    } else {
      const QJsonObject view = doc.object().value(QStringLiteral("view")).toObject();
      const double size = view.value(QStringLiteral("point_size")).toDouble(defaults.pointSize);
      if (size >= 1.0 && size <= 20.0) {
        defaults.pointSize = size;
      } else {
        problems << QStringLiteral("%1: view.point_size must be 1..20").arg(path);
      }
      if (const auto mode = colorModeFromName(view.value(QStringLiteral("color_mode")).toString())) {
        defaults.colorMode = *mode;
      }
      const double lod = view.value(QStringLiteral("level_of_detail_points")).toDouble(0.0);
      if (lod >= 1000.0) {
        defaults.levelOfDetailPoints = static_cast<std::size_t>(lod);
      }
      for (const auto& [key, target] :
           {std::pair<QString, QColor*>{QStringLiteral("background_top"), &defaults.backgroundTop},
            std::pair<QString, QColor*>{QStringLiteral("background_bottom"), &defaults.backgroundBottom}}) {
        const QColor color = QColor::fromString(view.value(key).toString());
        if (color.isValid()) {
          *target = color;
        }
      }
    }
  }
  defaults.problems = problems.join(QStringLiteral("; "));
  return defaults;
}

}  // namespace pomeseg::widgets
