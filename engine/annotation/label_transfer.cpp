#include "engine/annotation/label_transfer.h"

#include "engine/core/error.h"
#include "engine/core/progress.h"
#include "engine/perception/point_search.h"
#include "engine/perception/registration.h"

#include <cmath>
#include <map>

namespace pomeseg::annotation {

LabelTransfer transferLabels(const core::PointCloud& source, const core::PointLabels& labels,
                             const core::PointCloud& target, const LabelTransferOptions& options,
                             const std::stop_token& stop) {
  if (labels.size() != source.size() || !labels.valid()) {
    throw core::InputError(
        "labels", std::to_string(labels.size()) + " labels for a map of " + std::to_string(source.size()) + " points");
  }
  if (source.empty() || target.empty()) {
    throw core::InputError("label transfer", "both maps need points");
  }
  LabelTransfer out;
  // Align the labelled map to the target: its points are the "view", the initial alignment the prior.
  perception::RegistrationOptions registration;
  registration.distances = {options.maxOffset, options.maxOffset / 2.0, 0.012, 0.006};
  registration.maxCorrectionTranslation = options.maxOffset;
  registration.maxCorrectionRotation = options.maxRotation;
  registration.maxSourcePoints = 8000;
  registration.minInlierRatio = 0.3;
  registration.maxRmsResidual = 0.004;
  const perception::RegistrationTarget icpTarget(target, registration);
  const perception::RegistrationResult icp =
      perception::registerView(source, options.initial, icpTarget, registration, stop);
  core::throwIfStopRequested(stop);
  out.alignment = icp.pose;
  out.aligned = icp.accepted;
  out.decision = icp.decision;
  out.rmsResidual = icp.rmsResidual;
  out.inlierRatio = icp.inlierRatio;
  // The labelled points where the target sees them.
  std::vector<Eigen::Vector3f> moved;
  std::vector<std::uint32_t> index;
  const Eigen::Matrix3f r = out.alignment.rotation().cast<float>();
  const Eigen::Vector3f t = out.alignment.translation().cast<float>();
  for (std::uint32_t i = 0; i < source.size(); ++i) {
    if (labels.classes[i] != 0 && source.points[i].allFinite()) {
      moved.push_back(r * source.points[i] + t);
      index.push_back(i);
    }
  }
  out.suggestions = core::PointLabels::unlabelled(target.size());
  out.suggestions.entropy.assign(target.size(), 0.0F);
  if (moved.empty()) {
    return out;
  }
  const perception::PointSearch search(moved);
  std::vector<std::uint32_t> near;
  for (std::size_t p = 0; p < target.size(); ++p) {
    if ((p & 0xFFF) == 0) {
      core::throwIfStopRequested(stop);
    }
    search.withinRadius(target.points[p], static_cast<float>(options.radius), near);
    if (near.empty()) {
      continue;
    }
    std::map<std::pair<std::uint16_t, std::uint16_t>, int> votes;
    for (const std::uint32_t k : near) {
      const std::uint32_t i = index[k];
      ++votes[{labels.classes[i], labels.instances[i]}];
    }
    auto best = votes.begin();
    double entropy = 0.0;
    for (auto it = votes.begin(); it != votes.end(); ++it) {
      best = it->second > best->second ? it : best;
      const double q = static_cast<double>(it->second) / static_cast<double>(near.size());
      entropy -= q * std::log2(q);
    }
    out.suggestions.classes[p] = best->first.first;
    out.suggestions.instances[p] = best->first.second;
    out.suggestions.entropy[p] = static_cast<float>(entropy);
    ++out.labelled;
  }
  return out;
}

}  // namespace pomeseg::annotation
