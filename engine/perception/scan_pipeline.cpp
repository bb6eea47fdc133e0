#include "engine/perception/scan_pipeline.h"

#include "engine/core/error.h"
#include "engine/perception/back_projection.h"
#include "engine/perception/color_filter.h"
#include "engine/perception/depth_smoothing.h"
#include "engine/perception/outlier_filter.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <chrono>
#include <numbers>

namespace pomeseg::perception {
namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

core::PointCloud transformed(const core::PointCloud& cloud, const core::Pose& pose) {
  core::PointCloud out = cloud;
  const Eigen::Matrix3f r = pose.linear().cast<float>();
  const Eigen::Vector3f t = pose.translation().cast<float>();
  for (auto& p : out.points) {
    p = r * p + t;
  }
  return out;
}

/// Rigid transform T minimising the squared distances between T·from_i and to_i over a few
/// points attached to each camera (centre, and points along its axes), i.e. the best agreement of
/// a whole trajectory `from` with `to`.
core::Pose alignTrajectories(const std::vector<core::Pose>& from, const std::vector<core::Pose>& to) {
  const std::array<Eigen::Vector3d, 4> probes = {Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 0.5),
                                                 Eigen::Vector3d(0.1, 0, 0), Eigen::Vector3d(0, 0.1, 0)};
  Eigen::Matrix3Xd a(3, static_cast<Eigen::Index>(from.size() * probes.size()));
  Eigen::Matrix3Xd b(3, a.cols());
  Eigen::Index k = 0;
  for (std::size_t i = 0; i < from.size(); ++i) {
    for (const auto& p : probes) {
      a.col(k) = from[i] * p;
      b.col(k) = to[i] * p;
      ++k;
    }
  }
  core::Pose t = core::Pose::Identity();
  t.matrix() = Eigen::umeyama(a, b, false);
  return t;
}

core::PoseDifference median(std::vector<core::PoseDifference> d) {
  if (d.empty()) {
    return {};
  }
  std::vector<double> tr;
  std::vector<double> rot;
  for (const auto& x : d) {
    tr.push_back(x.translation);
    rot.push_back(x.rotation);
  }
  const auto mid = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  };
  return {mid(tr), mid(rot)};
}

void colourAndSupervoxels(PipelineResult& result, const PipelineConfig& config, const core::Progress& progress,
                          const std::stop_token& stop) {
  progress.report(0.0, "colour filter");
  auto start = Clock::now();
  result.map = selectPoints(result.mapFull, colorFilterIndices(result.mapFull, config.color));
  result.colorFilterMs = msSince(start);
  if (result.map.empty() && !result.mapFull.empty()) {
    const std::string filter =
        config.color.learned ? "model '" + config.color.learnedPath + "'" : "preset '" + config.colorPreset + "'";
    result.warnings.push_back("no point passed the colour filter (" + filter + "): nothing to segment");
  }
  core::throwIfStopRequested(stop);
  progress.report(0.3, "supervoxels");
  start = Clock::now();
  if (config.supervoxelsEnabled) {
    result.parts = extractSupervoxels(result.map, config.supervoxels);
  } else {
    result.parts.pointPart.assign(result.map.size(), -1);
  }
  result.supervoxelMs = msSince(start);
  std::vector<float> part(result.map.size(), -1.F);
  for (std::size_t i = 0; i < result.parts.pointPart.size() && i < part.size(); ++i) {
    part[i] = static_cast<float>(result.parts.pointPart[i]);
  }
  // An input that is itself a run's map (re-segmented) brings a "part" field of its own: this one replaces it.
  std::erase_if(result.map.fields, [](const core::ScalarField& f) { return f.name == "part"; });
  result.map.fields.push_back({"part", std::move(part)});
  progress.report(1.0, "done");
}

nlohmann::json difference(const core::PoseDifference& d) {
  return {{"translation_mm", d.translation * 1000.0}, {"rotation_deg", d.rotation * 180.0 / std::numbers::pi}};
}

}  // namespace

ScanPipeline::ScanPipeline(PipelineConfig config)
    : config_(std::move(config)), map_(config_.mapVoxel), registrationMap_(config_.registration.voxel, {}) {}

const ViewReport& ScanPipeline::addView(const core::RgbdFrame& frame, const std::stop_token& stop) {
  core::throwIfStopRequested(stop);
  ViewReport view;
  view.index = frame.index;
  view.stamp = frame.stamp;
  view.truePose = frame.truePose;
  const core::Pose prior = frame.reportedPose.value_or(views_.empty() || !views_.back().used ? core::Pose::Identity()
                                                                                             : views_.back().finalPose);
  view.finalPose = prior;
  view.registration.prior = prior;
  view.registration.pose = prior;
  auto start = Clock::now();
  core::PointCloud camera;
  try {
    if (!rays_ || !(rays_->intrinsics() == frame.intrinsics)) {
      rays_ = std::make_unique<PixelRays>(frame.intrinsics);
    }
    BackProjectionOptions bp;
    if (config_.rangeEnabled) {
      bp.minDepth = config_.rangeMin;
      bp.maxDepth = config_.rangeMax;
    }
    const core::ImageRgb8* color = frame.color.empty() ? nullptr : &frame.color;
    const core::ImageU16* labels = frame.labels ? &*frame.labels : nullptr;
    const core::ImageU16 depth = smoothDepth(frame.depth, frame.intrinsics.depthScale, config_.depthSmoothing);
    camera = backProject(depth, color, *rays_, std::nullopt, labels, frame.index, bp);
  } catch (const core::InputError& e) {
    view.skipped = std::string("bad frame: ") + e.what();
    views_.push_back(view);
    return views_.back();
  }
  view.rawPoints = camera.size();
  view.backProjectionMs = msSince(start);
  if (camera.empty()) {
    view.skipped = "no depth within range in this frame";
    views_.push_back(view);
    return views_.back();
  }
  anyLabels_ = anyLabels_ || camera.field("label") != nullptr;

  start = Clock::now();
  core::PointCloud reduced = voxelDownsample(camera, config_.viewVoxel);
  reduced = selectPoints(reduced, statisticalOutlierIndices(reduced, config_.outliers));
  view.keptPoints = reduced.size();
  view.filterMs = msSince(start);
  core::throwIfStopRequested(stop);

  start = Clock::now();
  if (map_.voxelCount() > 0 && config_.registration.enabled) {
    // Register against the part of the map the view can overlap (its predicted box + 5 cm).
    const core::PointCloud predicted = transformed(reduced, prior);
    const core::Bounds box = predicted.bounds();
    const core::PointCloud mapNow = registrationMap_.toCloud();
    const core::PointCloud nearby = selectPoints(
        mapNow,
        boxCropIndices(mapNow, box.min - Eigen::Vector3f::Constant(0.05F), box.max + Eigen::Vector3f::Constant(0.05F)));
    const RegistrationTarget target(nearby, config_.registration, true);
    view.registration = registerView(reduced, prior, target, config_.registration, stop);
  } else {
    view.registration.decision =
        map_.voxelCount() == 0 ? "first view: the map starts at the arm's pose" : "registration disabled";
  }
  view.finalPose = view.registration.pose;
  view.registrationMs = msSince(start);
  core::throwIfStopRequested(stop);

  start = Clock::now();
  const core::PointCloud placed = transformed(reduced, view.finalPose);
  map_.add(placed);
  if (config_.registration.enabled) {
    registrationMap_.add(placed);
  }
  view.mapMs = msSince(start);
  view.used = true;
  views_.push_back(view);
  return views_.back();
}

PipelineResult ScanPipeline::finish(const core::Progress& progress, const std::stop_token& stop) {
  const auto start = Clock::now();
  PipelineResult result;
  result.config = config_;
  result.views = views_;
  progress.report(0.0, "merging the map");
  result.mapFull = map_.toCloud();
  // Anchoring: registration chains views to the first one, whose arm pose carries its own error;
  // the arm's poses of all views together place the map better than any one of them.
  std::vector<core::Pose> finals;
  std::vector<core::Pose> priors;
  for (const auto& v : result.views) {
    if (v.used && v.registration.accepted) {
      finals.push_back(v.finalPose);
      priors.push_back(v.registration.prior);
    }
  }
  if (config_.anchorToArm && finals.size() >= 1) {
    // Include the first (reference) view, which is "accepted" implicitly.
    const auto first =
        std::find_if(result.views.begin(), result.views.end(), [](const ViewReport& v) { return v.used; });
    if (first != result.views.end() && !first->registration.accepted) {
      finals.push_back(first->finalPose);
      priors.push_back(first->registration.prior);
    }
    result.anchor = alignTrajectories(finals, priors);
    for (auto& v : result.views) {
      if (v.used) {
        v.finalPose = result.anchor * v.finalPose;
      }
    }
    result.mapFull = transformed(result.mapFull, result.anchor);
  }
  // Evaluation against true poses, when known.
  std::vector<core::PoseDifference> priorErrors;
  std::vector<core::PoseDifference> finalErrors;
  std::vector<core::Pose> estimated;
  std::vector<core::Pose> truth;
  for (auto& v : result.views) {
    result.summary.views += v.used ? 1 : 0;
    result.summary.accepted += v.registration.accepted ? 1 : 0;
    if (v.used && v.truePose) {
      v.priorError = core::poseDifference(v.registration.prior, *v.truePose);
      v.finalError = core::poseDifference(v.finalPose, *v.truePose);
      priorErrors.push_back(*v.priorError);
      finalErrors.push_back(*v.finalError);
      estimated.push_back(v.finalPose);
      truth.push_back(*v.truePose);
    }
  }
  result.summary.evaluated = finalErrors.size();
  result.summary.medianPrior = median(priorErrors);
  result.summary.medianFinal = median(finalErrors);
  if (estimated.size() >= 2) {
    const core::Pose align = alignTrajectories(estimated, truth);
    std::vector<core::PoseDifference> aligned;
    for (std::size_t i = 0; i < estimated.size(); ++i) {
      aligned.push_back(core::poseDifference(align * estimated[i], truth[i]));
    }
    result.summary.medianAligned = median(aligned);
  } else {
    result.summary.medianAligned = result.summary.medianFinal;
  }
  if (result.summary.views == 0) {
    result.warnings.push_back("no usable view: the map is empty");
  }
  for (const auto& v : result.views) {
    if (!v.skipped.empty()) {
      result.warnings.push_back("view " + std::to_string(v.index) + " skipped: " + v.skipped);
    } else if (v.registration.targetPoints > 0 && !v.registration.accepted && config_.registration.enabled) {
      result.warnings.push_back("view " + std::to_string(v.index) + " kept the arm's pose: " + v.registration.decision);
    }
  }
  core::throwIfStopRequested(stop);
  colourAndSupervoxels(result, config_, progress.subStage("map", 0.2, 1.0), stop);
  result.totalMs = msSince(start);
  for (const auto& v : result.views) {
    result.totalMs += v.totalMs();
  }
  return result;
}

PipelineResult processCloud(const core::PointCloud& cloud, const PipelineConfig& config, const core::Progress& progress,
                            const std::stop_token& stop) {
  const auto start = Clock::now();
  PipelineResult result;
  result.config = config;
  progress.report(0.0, "outlier removal");
  core::PointCloud finite;
  std::vector<std::size_t> keep;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (cloud.points[i].allFinite()) {
      keep.push_back(i);
    }
  }
  finite = selectPoints(cloud, keep);
  result.mapFull = selectPoints(finite, statisticalOutlierIndices(finite, config.outliers));
  if (result.mapFull.empty()) {
    result.warnings.push_back("the cloud has no points left after outlier removal");
  }
  core::throwIfStopRequested(stop);
  colourAndSupervoxels(result, config, progress.subStage("map", 0.2, 1.0), stop);
  result.totalMs = msSince(start);
  return result;
}

nlohmann::json PipelineResult::report() const {
  nlohmann::json perViewJson = nlohmann::json::array();
  for (const auto& v : this->views) {
    nlohmann::json j = {{"index", v.index}, {"stamp", v.stamp}, {"used", v.used}};
    if (!v.skipped.empty()) {
      j["skipped"] = v.skipped;
    }
    j["points_raw"] = v.rawPoints;
    j["points_kept"] = v.keptPoints;
    const auto& r = v.registration;
    j["registration"] = {{"accepted", r.accepted},
                         {"decision", r.decision},
                         {"converged", r.converged},
                         {"rms_residual_mm", std::isfinite(r.rmsResidual) ? r.rmsResidual * 1000.0 : -1.0},
                         {"inlier_ratio", r.inlierRatio},
                         {"correction", difference({r.correctionTranslation, r.correctionRotation})},
                         {"iterations", r.iterations},
                         {"source_points", r.sourcePoints},
                         {"target_points", r.targetPoints},
                         {"prior", core::toTum(r.prior)},
                         {"pose", core::toTum(v.finalPose)}};
    if (v.priorError) {
      j["error_prior"] = difference(*v.priorError);
    }
    if (v.finalError) {
      j["error_final"] = difference(*v.finalError);
    }
    j["timings_ms"] = {{"back_projection", v.backProjectionMs},
                       {"filters", v.filterMs},
                       {"registration", v.registrationMs},
                       {"map", v.mapMs},
                       {"total", v.totalMs()}};
    perViewJson.push_back(j);
  }
  std::vector<double> perView;
  for (const auto& v : this->views) {
    if (v.used) {
      perView.push_back(v.totalMs());
    }
  }
  std::sort(perView.begin(), perView.end());
  nlohmann::json out = {{"format", "pomeseg-report"},
                        {"version", 1},
                        {"views", perViewJson},
                        {"registration_summary",
                         {{"views_used", summary.views},
                          {"accepted", summary.accepted},
                          {"evaluated", summary.evaluated},
                          {"anchor", difference(core::poseDifference(core::Pose::Identity(), anchor))},
                          {"median_error_prior", difference(summary.medianPrior)},
                          {"median_error_final", difference(summary.medianFinal)},
                          {"median_error_aligned", difference(summary.medianAligned)}}},
                        {"map",
                         {{"points_registered", mapFull.size()},
                          {"points_after_color_filter", map.size()},
                          {"voxel_m", config.mapVoxel}}},
                        {"supervoxels",
                         {{"parts", parts.parts.size()},
                          {"adjacency_edges", parts.adjacency.size()},
                          {"voxel_resolution_m", config.supervoxels.voxelResolution},
                          {"seed_resolution_m", config.supervoxels.seedResolution}}},
                        {"timings_ms",
                         {{"per_view_median", perView.empty() ? 0.0 : perView[perView.size() / 2]},
                          {"per_view_max", perView.empty() ? 0.0 : perView.back()},
                          {"color_filter", colorFilterMs},
                          {"supervoxels", supervoxelMs},
                          {"total", totalMs}}},
                        {"config", pipelineConfigToJson(config)},
                        {"warnings", warnings}};
  return out;
}

}  // namespace pomeseg::perception
