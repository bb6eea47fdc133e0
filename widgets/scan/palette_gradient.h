/// @brief paintPaletteGradient: a scalar palette painted across a rectangle, for the docks' colour scales.
#pragma once

#include "engine/core/color_map.h"

#include <QRect>

class QPainter;

namespace pomeseg::widgets {

/// Paints `palette` across `bar` from its value 0 at the left to 1 at the right (`reversed`: 1 to 0), one line per
/// pixel column.
void paintPaletteGradient(QPainter& painter, const QRect& bar, core::ScalarPalette palette, bool reversed = false);

}  // namespace pomeseg::widgets
