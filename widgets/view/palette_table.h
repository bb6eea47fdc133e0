/// @brief fillPaletteTable: a VTK lookup table sampled from one of core's scalar palettes.
#pragma once

#include "engine/core/color_map.h"

class vtkLookupTable;

namespace pomeseg::widgets {

/// 256 entries of `palette` (core::scalarColor), built: what the height colouring and the in-view colour bar use, so
/// the points and their legend carry the same colours. Threading: GUI thread (a VTK object).
void fillPaletteTable(vtkLookupTable* table, core::ScalarPalette palette);

}  // namespace pomeseg::widgets
