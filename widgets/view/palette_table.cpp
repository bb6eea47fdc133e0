#include "widgets/view/palette_table.h"

#include <vtkLookupTable.h>

namespace pomeseg::widgets {

void fillPaletteTable(vtkLookupTable* table, core::ScalarPalette palette) {
  constexpr int kEntries = 256;
  table->SetNumberOfTableValues(kEntries);
  for (int i = 0; i < kEntries; ++i) {
    const core::Rgb8 c = core::scalarColor(palette, static_cast<double>(i) / (kEntries - 1));
    table->SetTableValue(i, c.r / 255.0, c.g / 255.0, c.b / 255.0, 1.0);
  }
  table->Build();
}

}  // namespace pomeseg::widgets
