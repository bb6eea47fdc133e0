/// @brief guardWheel: in a scrolled panel the mouse wheel scrolls the panel unless a field has the keyboard focus.
#pragma once

class QWidget;

namespace pomeseg::widgets {

/// Every spin box, combo box and slider under `root` (at the time of the call) stops taking the wheel while it lacks
/// the keyboard focus: the wheel goes to its parent instead, so a scroll area around `root` scrolls, and a value
/// changes only in the field the user clicked or tabbed into. Their focus policy becomes Qt::StrongFocus (the wheel no
/// longer gives focus). Threading: GUI thread.
void guardWheel(QWidget* root);

}  // namespace pomeseg::widgets
