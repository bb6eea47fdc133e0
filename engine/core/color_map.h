/// @brief The colour maps every view, plot and export uses: viridis for scalars, a categorical palette for objects.
#pragma once

#include "engine/core/point_cloud.h"

namespace pomeseg::core {

/// Viridis (perceptually uniform, colour-blind safe) at `t` in [0, 1], from dark blue through teal and green to
/// yellow; values outside are clamped and NaN gives the bottom colour. Five stops of matplotlib's map, linearly
/// interpolated. The 3D view's lookup tables (heights, entropies, surface std) and the 2D plots all sample this.
[[nodiscard]] Rgb8 viridis(double t);

/// Magma (perceptually uniform, black through purple and orange to pale yellow), same conventions: the palette of a
/// second quantity shown beside viridis (the apple surfaces' standard deviation beside the parts' entropy).
[[nodiscard]] Rgb8 magma(double t);

/// Which scalar palette a quantity uses.
enum class ScalarPalette { Viridis, Magma };
[[nodiscard]] Rgb8 scalarColor(ScalarPalette palette, double t);

/// The colour of object / chain / instance `label` (0, 1, …): twelve well-separated colours, repeating; negative
/// labels (background, no object) are grey.
[[nodiscard]] Rgb8 categoricalColor(int label);

/// The categorical colours at least `minDistance` (RGB, 0–441) from every colour of `reserved` (a class table's, a
/// highlight), in palette order: instance colours that can never be taken for a class. The whole palette when none is
/// far enough.
[[nodiscard]] std::vector<Rgb8> paletteAvoiding(const std::vector<Rgb8>& reserved, double minDistance = 80.0);

/// The review highlight of the 3D view: magenta, which neither viridis (entropy, heights) nor the standard classes
/// use.
inline constexpr Rgb8 kHighlightColor{255, 0, 255};

}  // namespace pomeseg::core
