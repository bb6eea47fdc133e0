/// @brief launchGui: what the pomeseg program does with its parsed options — the main window, the demo or the file,
/// batch screenshots — shared by main() and the tests that drive the program's window.
#pragma once

#include "app/gui/gui_options.h"
#include "widgets/window/main_window.h"

#include <functional>
#include <memory>

namespace pomeseg::app {

/// The running program's window. Threading: GUI thread only; needs a QApplication.
struct GuiLaunch {
  std::unique_ptr<widgets::MainWindow> window;
  bool batch = false;  ///< --screenshot: the application exits when the image is written
  int status = 0;      ///< batch mode's exit status, set before QApplication::exit
};

/// Shows the window and opens the demo (with --preset/--views/--seed also set in the Scan
/// panel) or the file; in batch mode saves the screenshot when loading ends and exits the
/// application (status 1 on any failure, with a line on stderr).
/// `beforeShow` runs on the new window first (main() routes VTK's messages to its log there).
[[nodiscard]] std::unique_ptr<GuiLaunch> launchGui(const GuiOptions& options,
                                                   const std::function<void(widgets::MainWindow&)>& beforeShow = {});

}  // namespace pomeseg::app
