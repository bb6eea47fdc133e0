#include "widgets/scan/palette_gradient.h"

#include <QColor>
#include <QPainter>

#include <algorithm>

namespace pomeseg::widgets {

void paintPaletteGradient(QPainter& painter, const QRect& bar, core::ScalarPalette palette, bool reversed) {
  for (int x = 0; x < bar.width(); ++x) {
    const double t = static_cast<double>(x) / std::max(1, bar.width() - 1);
    const core::Rgb8 c = core::scalarColor(palette, reversed ? 1.0 - t : t);
    painter.setPen(QColor(c.r, c.g, c.b));
    painter.drawLine(bar.left() + x, bar.top(), bar.left() + x, bar.bottom());
  }
}

}  // namespace pomeseg::widgets
