/// @brief The colour maps every view, plot and export uses: viridis for scalars, a categorical palette for objects.
#pragma once

#include "engine/core/point_cloud.h"

namespace pomeseg::core {

/// Viridis (perceptually uniform, colour-blind safe) at `t` in [0, 1], from dark blue through teal and green to
/// yellow; values outside are clamped and NaN gives the bottom colour. Five stops of matplotlib's map, linearly
/// interpolated. The 3D view's lookup tables (heights, entropies, surface std) and the 2D plots all sample this.
[[nodiscard]] Rgb8 viridis(double t);

/// The colour of object / chain / instance `label` (0, 1, …): twelve well-separated colours, repeating; negative
/// labels (background, no object) are grey.
[[nodiscard]] Rgb8 categoricalColor(int label);

}  // namespace pomeseg::core
