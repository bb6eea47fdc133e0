#include "engine/annotation/review.h"

#include <algorithm>
#include <map>

namespace pomeseg::annotation {
namespace {

/// Entropy, centroid and majority class of each grouped item, then the order.
std::vector<ReviewItem> finish(std::map<std::int32_t, ReviewItem> groups, const core::PointCloud& cloud,
                               const core::PointLabels& suggestions, bool meanEntropy) {
  std::vector<ReviewItem> out;
  out.reserve(groups.size());
  const bool hasEntropy = suggestions.entropy.size() == suggestions.size();
  for (auto& [id, item] : groups) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    std::size_t finite = 0;
    double entropy = 0.0;
    std::map<std::uint16_t, std::size_t> classes;
    for (const std::uint32_t p : item.points) {
      if (cloud.points[p].allFinite()) {
        sum += cloud.points[p].cast<double>();
        ++finite;
      }
      const double e = hasEntropy ? static_cast<double>(suggestions.entropy[p]) : 0.0;
      entropy = meanEntropy ? entropy + e : std::max(entropy, e);
      ++classes[suggestions.classes[p]];
    }
    item.entropy = meanEntropy && !item.points.empty() ? entropy / static_cast<double>(item.points.size()) : entropy;
    item.centroid =
        finite > 0 ? Eigen::Vector3f((sum / static_cast<double>(finite)).cast<float>()) : Eigen::Vector3f::Zero();
    item.classId = std::max_element(classes.begin(), classes.end(), [](const auto& a, const auto& b) {
                     return a.second < b.second;
                   })->first;
    out.push_back(std::move(item));
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const ReviewItem& a, const ReviewItem& b) { return a.entropy > b.entropy; });
  return out;
}

}  // namespace

std::vector<ReviewItem> reviewObjects(const core::PointCloud& cloud, const core::PointLabels& suggestions) {
  std::map<std::int32_t, ReviewItem> groups;
  for (std::size_t i = 0; i < suggestions.size() && i < cloud.size(); ++i) {
    if (const std::uint16_t instance = suggestions.instances[i]; instance != 0) {
      ReviewItem& item = groups[instance];
      item.kind = ReviewItem::Kind::Object;
      item.id = instance;
      item.points.push_back(static_cast<std::uint32_t>(i));
    }
  }
  return finish(std::move(groups), cloud, suggestions, true);
}

std::vector<ReviewItem> reviewParts(const core::PointCloud& cloud, const core::PointLabels& suggestions,
                                    const std::vector<std::int32_t>& pointPart, double minEntropy) {
  std::map<std::int32_t, ReviewItem> groups;
  for (std::size_t i = 0; i < pointPart.size() && i < cloud.size() && i < suggestions.size(); ++i) {
    if (const std::int32_t part = pointPart[i]; part >= 0) {
      ReviewItem& item = groups[part];
      item.kind = ReviewItem::Kind::Part;
      item.id = part;
      item.points.push_back(static_cast<std::uint32_t>(i));
    }
  }
  std::vector<ReviewItem> out = finish(std::move(groups), cloud, suggestions, false);
  std::erase_if(out, [&](const ReviewItem& item) { return item.entropy < minEntropy; });
  return out;
}

}  // namespace pomeseg::annotation
