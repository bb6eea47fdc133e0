/// @brief ScalarBarLayer: the colour bar of the quantity the 3D view colours by, drawn in the view (VTK's scalar bar).
#pragma once

#include "engine/core/color_map.h"

#include <QString>

#include <memory>
#include <optional>

class vtkRenderer;

namespace pomeseg::widgets {

/// What a colour bar shows: a title with its unit, the range its palette spans.
struct ScalarBarSpec {
  QString title;
  double low = 0.0;
  double high = 1.0;
  core::ScalarPalette palette = core::ScalarPalette::Viridis;
  bool operator==(const ScalarBarSpec&) const = default;
};

/// A vtkScalarBarActor at the right edge of the view with a 256-entry lookup table sampled from the spec's palette
/// (the same colours the points or surfaces carry). Threading: GUI thread, as every VTK object of the view.
class ScalarBarLayer {
 public:
  explicit ScalarBarLayer(vtkRenderer* renderer);
  ~ScalarBarLayer();
  ScalarBarLayer(const ScalarBarLayer&) = delete;
  ScalarBarLayer& operator=(const ScalarBarLayer&) = delete;

  /// Shows the bar (nullopt hides it).
  void set(const std::optional<ScalarBarSpec>& spec);
  [[nodiscard]] const std::optional<ScalarBarSpec>& spec() const { return spec_; }

 private:
  struct Parts;
  std::unique_ptr<Parts> parts_;
  std::optional<ScalarBarSpec> spec_;
};

}  // namespace pomeseg::widgets
