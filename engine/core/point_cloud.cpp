#include "engine/core/point_cloud.h"

#include <algorithm>

namespace pomeseg::core {

const ScalarField* PointCloud::field(const std::string& name) const {
  const auto it = std::find_if(fields.begin(), fields.end(), [&](const ScalarField& f) { return f.name == name; });
  return it == fields.end() ? nullptr : &*it;
}

bool PointCloud::valid() const {
  if (!colors.empty() && colors.size() != points.size()) {
    return false;
  }
  if (std::any_of(fields.begin(), fields.end(),
                  [&](const ScalarField& f) { return f.values.size() != points.size(); })) {
    return false;
  }
  return static_cast<std::size_t>(width) * height == points.size() || (height == 1 && width == 0 && points.empty());
}

Bounds PointCloud::bounds() const {
  Bounds b;
  for (const auto& p : points) {
    if (isFinitePoint(p)) {
      b.extend(p);
    }
  }
  return b;
}

void PointCloud::reserve(std::size_t n) {
  points.reserve(n);
  if (!colors.empty()) {
    colors.reserve(n);
  }
  for (auto& f : fields) {
    f.values.reserve(n);
  }
}

}  // namespace pomeseg::core
