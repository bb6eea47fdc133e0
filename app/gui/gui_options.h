/// @brief GuiOptions: the pomeseg GUI's command line (--open, --demo, --screenshot, --size, ...).
#pragma once

#include "widgets/view/color_mode.h"

#include <QSize>
#include <QString>
#include <QStringList>

#include <cstdint>
#include <optional>

namespace pomeseg::app {

struct GuiOptions {
  QString openFile;                                 ///< --open FILE or the positional FILE
  bool demo = false;                                ///< --demo: the simulated orchard (also the default without a file)
  QString preset = QStringLiteral("trellis-demo");  ///< --preset NAME or --scene FILE for the simulated orchard
  int views = 5;                                    ///< --views
  std::uint64_t seed = 1;                           ///< --seed
  bool sceneGiven = false;    ///< one of --preset, --views, --seed was given: the Scan panel starts from them
  bool scan = false;          ///< --scan: start the active scan right away (as the Scan dock's Start)
  bool listBindings = false;  ///< --list-bindings: print every key and mouse binding (Markdown) and exit
  QString screenshot;         ///< --screenshot OUT.png: render, save, exit
  QSize viewSize;             ///< --size WxH of the 3D view (screenshots default to 1024x768)
  std::optional<widgets::ColorMode> colorMode;
  std::optional<double> pointSize;
  std::optional<std::uint64_t>
      memoryLimit;  ///< --memory-limit SIZE: the ceiling for files opened (core::memoryCeiling)
};

/// Parses `arguments` (argv as strings). A bad command line throws core::InputError (its reason is the one line the
/// program prints); --help and --version print and exit the process.
[[nodiscard]] GuiOptions parseGuiOptions(const QStringList& arguments);

}  // namespace pomeseg::app
