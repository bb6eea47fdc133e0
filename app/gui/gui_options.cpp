#include "app/gui/gui_options.h"

#include "engine/core/error.h"
#include "engine/core/memory_ceiling.h"
#include "engine/sim/scene_spec.h"

#include <QCommandLineParser>
#include <QCoreApplication>
#include <QFileInfo>
#include <QRegularExpression>

namespace pomeseg::app {
namespace {

/// A bad command line: one line, as the program prints it.
[[noreturn]] void fail(const QString& message) {
  throw core::InputError("pomeseg", message.toStdString());
}

QStringList presetNames() {
  QStringList names;
  for (const std::string& name : sim::presetNames()) {
    names << QString::fromStdString(name);
  }
  return names;
}

}  // namespace

GuiOptions parseGuiOptions(const QStringList& arguments) {
  QCommandLineParser parser;
  parser.setApplicationDescription(
      QStringLiteral("pomeseg: multi-view probabilistic segmentation of pome fruit with a low-cost RGB-D camera."));
  const QCommandLineOption helpOption = parser.addHelpOption();
  const QCommandLineOption versionOption = parser.addVersionOption();
  const QCommandLineOption open(QStringLiteral("open"), QStringLiteral("Open a PCD or PLY point cloud."),
                                QStringLiteral("FILE"));
  const QCommandLineOption demo(QStringLiteral("demo"),
                                QStringLiteral("Start on the simulated orchard (the default without a file)."));
  const QStringList presets = presetNames();
  const QCommandLineOption preset(
      QStringLiteral("preset"),
      QStringLiteral("Scene of the simulated orchard: %1.").arg(presets.join(QStringLiteral(", "))),
      QStringLiteral("NAME"), presets.value(0));
  const QCommandLineOption views(QStringLiteral("views"), QStringLiteral("Views of the simulated scan (1-50)."),
                                 QStringLiteral("N"), QStringLiteral("5"));
  const QCommandLineOption seed(QStringLiteral("seed"), QStringLiteral("Seed of the simulated scene."),
                                QStringLiteral("S"), QStringLiteral("1"));
  const QCommandLineOption screenshot(QStringLiteral("screenshot"),
                                      QStringLiteral("Render the view to OUT (.png or .jpg) and exit."),
                                      QStringLiteral("OUT"));
  const QCommandLineOption size(QStringLiteral("size"), QStringLiteral("Size of the 3D view in pixels (e.g. 800x600)."),
                                QStringLiteral("WxH"));
  const QCommandLineOption color(QStringLiteral("color-mode"), QStringLiteral("rgb, height or uniform."),
                                 QStringLiteral("MODE"));
  const QCommandLineOption pointSize(QStringLiteral("point-size"), QStringLiteral("Point size in pixels (1-20)."),
                                     QStringLiteral("N"));
  const QCommandLineOption scan(
      QStringLiteral("scan"),
      QStringLiteral("Start the active scan of the simulated orchard right away (as Start in the Scan dock)."));
  const QCommandLineOption listBindings(
      QStringLiteral("list-bindings"),
      QStringLiteral("Print every key and mouse binding (Markdown, as docs/keyboard.md) and exit."));
  const QCommandLineOption sceneFile(
      QStringLiteral("scene"), QStringLiteral("A scene file (JSON) instead of the preset."), QStringLiteral("FILE"));
  const QCommandLineOption memoryLimit(
      QStringLiteral("memory-limit"),
      QStringLiteral("Refuse files that would need more memory than SIZE (512M, 8G; 0: no ceiling; default: "
                     "POMESEG_MEMORY_LIMIT, else 80 % of the memory this process may use)."),
      QStringLiteral("SIZE"));
  parser.addOptions({open, demo, preset, sceneFile, views, seed, scan, screenshot, size, color, pointSize, listBindings,
                     memoryLimit});
  parser.addPositionalArgument(QStringLiteral("FILE"), QStringLiteral("Point cloud to open (same as --open)."),
                               QStringLiteral("[FILE]"));

  if (!parser.parse(arguments)) {
    fail(parser.errorText());
  }
  if (parser.isSet(helpOption)) {
    parser.showHelp(0);  // prints and exits the process with status 0
  }
  if (parser.isSet(versionOption)) {
    parser.showVersion();
  }

  GuiOptions options;
  const QStringList positional = parser.positionalArguments();
  if (positional.size() > 1) {
    fail(QStringLiteral("more than one FILE given: %1").arg(positional.join(QLatin1Char(' '))));
  }
  if (parser.isSet(open) && !positional.isEmpty()) {
    fail(QStringLiteral("give the file either with --open or as FILE, not both"));
  }
  options.openFile = parser.isSet(open) ? parser.value(open) : positional.value(0);
  options.demo = parser.isSet(demo);
  if (options.demo && !options.openFile.isEmpty()) {
    fail(QStringLiteral("--demo and --open cannot be combined"));
  }
  options.preset = parser.value(preset);
  options.sceneGiven = parser.isSet(preset) || parser.isSet(sceneFile) || parser.isSet(views) || parser.isSet(seed);
  if (parser.isSet(sceneFile)) {
    if (parser.isSet(preset)) {
      fail(QStringLiteral("give either --preset or --scene, not both"));
    }
    if (!QFileInfo(parser.value(sceneFile)).isFile()) {
      fail(QStringLiteral("--scene '%1': no such file").arg(parser.value(sceneFile)));
    }
    options.preset = parser.value(sceneFile);  // sim::loadScene reads a preset's name or a scene file
  } else if (!presets.contains(options.preset)) {
    fail(QStringLiteral("--preset '%1': expected one of %2").arg(options.preset, presets.join(QStringLiteral(", "))));
  }
  options.scan = parser.isSet(scan);
  options.listBindings = parser.isSet(listBindings);
  if (options.scan && !options.openFile.isEmpty()) {
    fail(QStringLiteral("--scan scans the simulated orchard: it cannot be combined with a file"));
  }
  bool ok = false;
  options.views = parser.value(views).toInt(&ok);
  if (!ok || options.views < 1 || options.views > 50) {
    fail(QStringLiteral("--views '%1': expected a whole number 1..50").arg(parser.value(views)));
  }
  options.seed = parser.value(seed).toULongLong(&ok);
  if (!ok) {
    fail(QStringLiteral("--seed '%1': expected a non-negative whole number").arg(parser.value(seed)));
  }
  if (parser.isSet(memoryLimit)) {
    const std::string text = parser.value(memoryLimit).toStdString();
    options.memoryLimit = core::parseByteSize(text);
    if (!options.memoryLimit) {
      fail(QStringLiteral("--memory-limit '%1': expected a size such as 512M or 8G").arg(parser.value(memoryLimit)));
    }
  }
  options.screenshot = parser.value(screenshot);
  if (parser.isSet(size)) {
    const auto match = QRegularExpression(QStringLiteral("^(\\d{1,5})x(\\d{1,5})$")).match(parser.value(size));
    const int w = match.hasMatch() ? match.captured(1).toInt() : 0;
    const int h = match.hasMatch() ? match.captured(2).toInt() : 0;
    if (w < 64 || h < 64 || w > 8192 || h > 8192) {
      fail(QStringLiteral("--size '%1': expected WxH with each side 64..8192").arg(parser.value(size)));
    }
    options.viewSize = QSize(w, h);
  } else if (!options.screenshot.isEmpty()) {
    options.viewSize = QSize(1024, 768);
  }
  if (parser.isSet(color)) {
    options.colorMode = widgets::colorModeFromName(parser.value(color));
    if (!options.colorMode) {
      fail(QStringLiteral("--color-mode '%1': expected rgb, height or uniform").arg(parser.value(color)));
    }
  }
  if (parser.isSet(pointSize)) {
    ok = false;
    const double value = parser.value(pointSize).toDouble(&ok);
    if (!ok || value < 1.0 || value > 20.0) {
      fail(QStringLiteral("--point-size '%1': expected a number 1..20").arg(parser.value(pointSize)));
    }
    options.pointSize = value;
  }
  return options;
}

}  // namespace pomeseg::app
