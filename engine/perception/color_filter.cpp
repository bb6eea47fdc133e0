#include "engine/perception/color_filter.h"

#include <algorithm>
#include <cmath>

namespace pomeseg::perception {

Eigen::Vector3f rgbToHsv(const core::Rgb8& c) {
  const float r = c.r / 255.F;
  const float g = c.g / 255.F;
  const float b = c.b / 255.F;
  const float max = std::max({r, g, b});
  const float min = std::min({r, g, b});
  const float delta = max - min;
  float h = 0.F;
  if (delta > 1e-6F) {
    if (max == r) {
      h = std::fmod((g - b) / delta, 6.F);
    } else if (max == g) {
      h = (b - r) / delta + 2.F;
    } else {
      h = (r - g) / delta + 4.F;
    }
    h /= 6.F;
    if (h < 0.F) {
      h += 1.F;
    }
  }
  const float s = max > 1e-6F ? delta / max : 0.F;
  return {h, s, max};
}

float hsvDistance(const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& w) {
  float dh = std::abs(a.x() - b.x());
  dh = std::min(dh, 1.F - dh);
  const float ds = a.y() - b.y();
  const float dv = a.z() - b.z();
  return std::sqrt(w.x() * dh * dh + w.y() * ds * ds + w.z() * dv * dv);
}

const std::vector<std::string>& colorFilterPresetNames() {
  static const std::vector<std::string> names = {"red", "green", "bicolour", "apples"};
  return names;
}

std::optional<ColorFilterOptions> colorFilterPreset(const std::string& name) {
  const ColorModel red{{0.0F, 0.6F, 0.45F}, 0.07F};     // hue wraps: 0.93..0.07
  const ColorModel yellow{{0.13F, 0.6F, 0.6F}, 0.05F};  // the yellow side of bicolour apples
  const ColorModel green{{0.2F, 0.55F, 0.7F}, 0.035F};  // apple green; leaf green starts at ~0.25
  ColorFilterOptions o;
  if (name == "red") {
    o.models = {red};
  } else if (name == "green") {
    o.models = {green};
  } else if (name == "bicolour") {
    o.models = {red, yellow};
  } else if (name == "apples") {
    o.models = {red, yellow, green};
  } else {
    return std::nullopt;
  }
  return o;
}

std::vector<std::size_t> colorFilterIndices(const core::PointCloud& cloud, const ColorFilterOptions& options) {
  std::vector<std::size_t> kept;
  kept.reserve(cloud.size());
  if (!options.enabled || !cloud.hasColors() || (options.models.empty() && !options.learned)) {
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      kept.push_back(i);
    }
    return kept;
  }
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (colorFilterKeeps(cloud.colors[i], options)) {
      kept.push_back(i);
    }
  }
  return kept;
}

bool colorFilterKeeps(const core::Rgb8& color, const ColorFilterOptions& options) {
  if (!options.enabled) {
    return true;
  }
  if (options.learned) {
    return options.learned->keeps(color);
  }
  return hsvModelsKeep(rgbToHsv(color), options);
}

bool hsvModelsKeep(const Eigen::Vector3f& hsv, const ColorFilterOptions& options) {
  if (!options.enabled || options.models.empty()) {
    return true;
  }
  if (hsv.y() < options.minSaturation) {
    return false;
  }
  return std::any_of(options.models.begin(), options.models.end(), [&](const ColorModel& model) {
    return hsvDistance(hsv, model.hsv, options.weights) <= model.tolerance * options.toleranceScale;
  });
}

core::PointCloud selectPoints(const core::PointCloud& cloud, const std::vector<std::size_t>& indices) {
  core::PointCloud out;
  out.points.reserve(indices.size());
  if (cloud.hasColors()) {
    out.colors.reserve(indices.size());
  }
  for (const auto& f : cloud.fields) {
    out.fields.push_back({f.name, {}});
    out.fields.back().values.reserve(indices.size());
  }
  for (const std::size_t i : indices) {
    out.points.push_back(cloud.points[i]);
    if (cloud.hasColors()) {
      out.colors.push_back(cloud.colors[i]);
    }
    for (std::size_t f = 0; f < cloud.fields.size(); ++f) {
      out.fields[f].values.push_back(cloud.fields[f].values[i]);
    }
  }
  out.width = static_cast<std::uint32_t>(out.points.size());
  out.height = 1;
  return out;
}

}  // namespace pomeseg::perception
