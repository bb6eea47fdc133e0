/// @brief keyBindings: every key and mouse binding of the main window, read from the objects that carry them.
#pragma once

#include <QString>

#include <vector>

class QMainWindow;

namespace pomeseg::widgets {

/// One row of the keyboard help.
struct KeyBinding {
  QString section;  ///< "3D view", a menu ("File", "Label", …) or a dock ("Scan")
  QString input;    ///< "Ctrl+O", "Left drag", …
  QString action;   ///< what it does
};

/// The 3D view's own gestures and keys (PointCloudView::bindings()), then every action with a shortcut in the
/// window's menus (in menu order, sub-menus included), then every button with a shortcut in a dock. Nothing is
/// typed twice: the help is what the program does. A view key that an action also carries is listed once, with
/// the action.
/// Threading: GUI thread only.
[[nodiscard]] std::vector<KeyBinding> keyBindings(const QMainWindow& window);

/// The bindings as the Help > Keyboard and Mouse dialog shows them (an HTML table by section).
[[nodiscard]] QString keyBindingsHtml(const std::vector<KeyBinding>& bindings);
/// The bindings as Markdown (`pomeseg --list-bindings`, docs/keyboard.md).
[[nodiscard]] QString keyBindingsMarkdown(const std::vector<KeyBinding>& bindings);

}  // namespace pomeseg::widgets
