#include "engine/scan/active_scan.h"

#include "engine/core/error.h"
#include "engine/perception/point_search.h"
#include "engine/planning/collision_checker.h"
#include "engine/planning/planning_scene.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>

namespace pomeseg::scan {
namespace {

double msSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

std::vector<planning::InterestPoint> interestPoints(const perception::PipelineResult& map,
                                                    const segmentation::SegmentationResult& segmentation) {
  std::vector<planning::InterestPoint> out;
  const auto& entropy = segmentation.posterior.entropy;
  for (std::size_t i = 0; i < map.parts.parts.size() && i < entropy.size(); ++i) {
    const auto& part = map.parts.parts[i];
    if (entropy[i] <= 1e-3) {
      continue;
    }
    const float weight =
        static_cast<float>(entropy[i]) / static_cast<float>(std::max<std::size_t>(1, part.voxels.size()));
    for (const auto& v : part.voxels) {
      out.push_back({v, Eigen::Vector3f::Zero(), weight * 10.0F});
    }
  }
  // The unseen side of each apple: golden-spiral samples on its sphere far from any map point.
  const perception::PointSearch search(map.map.points);
  constexpr int kSamples = 64;
  for (const auto& apple : segmentation.apples) {
    for (int k = 0; k < kSamples; ++k) {
      const double z = 1.0 - 2.0 * (k + 0.5) / kSamples;
      const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
      const double phi = k * std::numbers::pi * (3.0 - std::sqrt(5.0));
      const Eigen::Vector3d n(r * std::cos(phi), r * std::sin(phi), z);
      const Eigen::Vector3f p = (apple.centre + apple.radius * n).cast<float>();
      std::uint32_t nearest = 0;
      float squared = 0.0F;
      if (!search.nearest(p, nearest, squared) || squared > 0.012F * 0.012F) {
        out.push_back({p, n.cast<float>(), static_cast<float>(apple.probability) / kSamples * 2.0F});
      }
    }
  }
  return out;
}

segmentation::SegmentationConfig interimConfig(const segmentation::SegmentationConfig& final) {
  segmentation::SegmentationConfig c = final;
  c.method = "dp-gpis";  // the information selection needs the sampler's entropy
  c.sampler.chains = 1;
  c.sampler.sweeps = 40;
  c.sampler.burnIn = 15;
  c.surfaces = false;
  return c;
}

segmentation::SensorViewpoints sensorViewpoints(const perception::PipelineResult& result) {
  segmentation::SensorViewpoints viewpoints;
  int used = 0;
  for (const auto& v : result.views) {
    if (v.used) {
      viewpoints.cameraCentres[v.index] = v.finalPose.translation();
      viewpoints.fallback += v.finalPose.translation();
      ++used;
    }
  }
  viewpoints.fallback /= std::max(1, used);
  return viewpoints;
}

std::vector<planning::InterestPoint> frontierPoints(const planning::TrellisPlane& plane, const core::PointCloud& map,
                                                    const std::vector<core::Pose>& history,
                                                    const core::CameraIntrinsics& intrinsics, double spacing,
                                                    double margin, float weight) {
  const auto seenBefore = [&](const Eigen::Vector3d& p) {
    for (const auto& camera : history) {
      const Eigen::Vector3d pc = camera.inverse() * p;
      if (pc.z() < 0.2 || pc.z() > 1.5) {
        continue;
      }
      const Eigen::Vector2d px = intrinsics.project(pc);
      if (px.x() >= 0 && px.y() >= 0 && px.x() < intrinsics.width && px.y() < intrinsics.height) {
        return true;
      }
    }
    return false;
  };
  std::vector<planning::InterestPoint> out;
  const perception::PointSearch search(map.points);
  const Eigen::Vector3d normal = plane.normal.normalized();
  const Eigen::Vector3d along = Eigen::Vector3d::UnitZ().cross(normal).normalized();
  const double a0 = std::min(plane.extentAlong.x(), plane.extentAlong.y()) - margin;
  const double a1 = std::max(plane.extentAlong.x(), plane.extentAlong.y()) + margin;
  const double z0 = std::min(plane.extentZ.x(), plane.extentZ.y()) - margin;
  const double z1 = std::max(plane.extentZ.x(), plane.extentZ.y()) + margin;
  const auto limit = static_cast<float>(spacing * spacing);
  for (double a = a0; a <= a1; a += spacing) {
    for (double z = z0; z <= z1; z += spacing) {
      Eigen::Vector3d p = plane.point + a * along;
      p.z() = z;
      std::uint32_t nearest = 0;
      float squared = 0.0F;
      if ((!search.nearest(p.cast<float>(), nearest, squared) || squared > limit) && !seenBefore(p)) {
        out.push_back({p.cast<float>(), normal.cast<float>(), weight});
      }
    }
  }
  return out;
}

namespace {

/// One move of the scan: planned and executed in one request, or previewed first.
devices::MoveResult moveArm(devices::ArmController& arm, devices::MoveRequest request, const ActiveScanOptions& options,
                            int view, const core::Pose& target, const std::stop_token& stop) {
  if (!options.preview) {
    return arm.move(request, stop);
  }
  request.execute = false;
  devices::MoveResult planned = arm.move(request, stop);
  core::throwIfStopRequested(stop);
  if (!planned.success) {
    return planned;
  }
  const PreviewDecision decision = options.preview(MovePreview{view, target, &planned, request.speedScale});
  core::throwIfStopRequested(stop);
  if (decision == PreviewDecision::Skip) {
    planned.success = false;
    planned.stage = "preview";
    planned.reason = "skipped by the operator";
    return planned;
  }
  devices::MoveRequest follow;
  follow.path = planned.path;
  follow.planner = request.planner;
  follow.timeout = request.timeout;
  follow.speedScale = request.speedScale;
  devices::MoveResult executed = arm.move(follow, stop);
  // What planned the path is the preview's: keep its planner, attempts and timings.
  executed.planner = planned.planner;
  executed.attempts = std::move(planned.attempts);
  executed.ikMs = planned.ikMs;
  executed.planMs = planned.planMs;
  return executed;
}

}  // namespace

ActiveScanResult runActiveScan(devices::CameraSource& camera, devices::ArmController& arm,
                               const ActiveScanOptions& options, const core::Progress& progress,
                               const std::stop_token& stop, const ViewCallback& onView) {
  if (options.views < 1 || options.views > 200) {
    throw core::InputError("views", "must be 1..200, got " + std::to_string(options.views));
  }
  ActiveScanResult result{{}, std::nullopt, perception::ScanPipeline(options.pipeline), {}, {}, std::nullopt};
  const std::stop_callback halt(stop, [&arm] { arm.stop(); });
  const robot::SawyerModel model;
  const robot::CameraMount& mount = options.mount;
  auto body = std::make_shared<const planning::RobotBody>(model, mount);
  std::vector<core::Pose> history;

  const auto capture = [&](ActiveView view) {
    core::throwIfStopRequested(stop);
    std::optional<core::RgbdFrame> frame = camera.grab(stop);
    core::throwIfStopRequested(stop);
    if (!frame) {
      throw core::InputError(camera.describe(), "the camera gave no frame for view " + std::to_string(view.index + 1));
    }
    frame->index = view.index;
    (void)result.pipeline.addView(*frame, stop);
    view.camera = frame->reportedPose.value_or(arm.state().camera);
    history.push_back(view.camera);
    if (options.keepFrames) {
      result.frames.push_back(std::move(*frame));
    }
    result.views.push_back(view);
    if (onView) {
      onView(result.views.back(), result.pipeline);
    }
  };
  ActiveView first;
  if (options.startView) {
    progress.report(0.0, "moving to the start view");
    // The roll about the optical axis is free: try the upright view first, then rolled ones.
    for (const double roll : {0.0, std::numbers::pi, 0.5 * std::numbers::pi, -0.5 * std::numbers::pi}) {
      devices::MoveRequest request;
      request.camera = *options.startView * Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ());
      request.planner = options.planner;
      request.timeout = options.planTimeout;
      request.speedScale = options.speedScale;
      first.move = moveArm(arm, request, options, 0, *request.camera, stop);
      core::throwIfStopRequested(stop);
      if (first.move.success || first.move.stage != "ik") {
        break;
      }
    }
    if (!first.move.success) {
      throw core::InputError("start view",
                             "the arm cannot reach the start view: " + first.move.stage + ": " + first.move.reason);
    }
  }
  progress.report(0.02, "view 1");
  capture(first);

  // Information mode: the interim posterior streams from view to view (the chains continue, they do not restart).
  std::optional<segmentation::SegmentationResult> lastInterim;
  for (int index = 1; index < options.views; ++index) {
    core::throwIfStopRequested(stop);
    const double base = static_cast<double>(index) / options.views;
    progress.report(base, "choosing view " + std::to_string(index + 1));
    const auto selectionStart = std::chrono::steady_clock::now();
    // The map so far: obstacles for the arm, occluders and interest for the selection.
    core::PointCloud snapshot = result.pipeline.snapshotMap();
    planning::PlanningScene scene;
    scene.addCanopy(snapshot, options.canopyVoxel);
    arm.setCanopy(scene.canopy, options.canopyVoxel);
    if (!result.plane) {
      result.plane = planning::fitTrellisPlane(snapshot, options.plane);
      if (!result.plane) {
        throw core::InputError("scan", "no trellis plane in the first snapshot: is the camera facing the canopy?");
      }
    }
    const planning::CollisionChecker checker(body, scene);
    const devices::ArmState state = arm.state();
    planning::ViewSphereOptions sphere = options.sphere;
    sphere.seed = options.sphere.seed * 7919 + static_cast<std::uint64_t>(index);
    std::vector<planning::ViewCandidate> candidates =
        planning::viewCandidates(*result.plane, sphere, model, mount, checker, state.joints, stop);
    planning::SelectionInput input;
    input.history = history;
    double posteriorMs = 0.0;
    const bool information = options.selection == planning::ViewSelection::Information;
    if (information || options.streamPosterior) {
      perception::PipelineResult interim = perception::processCloud(snapshot, options.pipeline, {}, stop);
      segmentation::SensorViewpoints viewpoints;
      for (const auto& p : history) {
        viewpoints.fallback += p.translation();
      }
      viewpoints.fallback /= static_cast<double>(history.size());
      for (std::size_t v = 0; v < result.pipeline.views().size(); ++v) {
        viewpoints.cameraCentres[result.pipeline.views()[v].index] = result.pipeline.views()[v].finalPose.translation();
      }
      const auto posteriorStart = std::chrono::steady_clock::now();
      segmentation::SegmentationConfig continued = options.interim;
      continued.sampler.sweeps = std::max(2, options.interimContinuedSweeps);
      continued.sampler.burnIn = continued.sampler.sweeps / 3;
      segmentation::SegmentationResult seg =
          lastInterim ? segmentation::segmentPartsContinuing(interim.parts, interim.map, viewpoints, continued,
                                                             *lastInterim, {}, stop)
                      : segmentation::segmentParts(interim.parts, interim.map, viewpoints, options.interim, {}, stop);
      posteriorMs = msSince(posteriorStart);
      if (information) {
        input.interest = interestPoints(interim, seg);
        const auto frontier = frontierPoints(*result.plane, snapshot, history, camera.intrinsics());
        input.interest.insert(input.interest.end(), frontier.begin(), frontier.end());
        input.map = &snapshot;
      }
      lastInterim = std::move(seg);
    }
    ActiveView view;
    view.index = index;
    view.posteriorMs = posteriorMs;
    view.posteriorContinued = posteriorMs > 0.0 && index > 1;
    view.candidates = static_cast<int>(candidates.size());
    view.reachable = static_cast<int>(
        std::count_if(candidates.begin(), candidates.end(), [](const auto& c) { return c.reachable; }));
    bool moved = false;
    for (int attempt = 0; attempt < options.attemptsPerView && !moved; ++attempt) {
      const std::optional<std::size_t> pick = planning::selectView(candidates, options.selection, input);
      if (!pick) {
        break;
      }
      view.selectionMs += msSince(selectionStart);
      view.attempts = attempt + 1;
      view.score = candidates[*pick].score;
      progress.report(base + 0.3 / options.views, "moving to view " + std::to_string(index + 1));
      devices::MoveRequest request;
      request.joints = candidates[*pick].joints;
      request.planner = options.planner;
      request.timeout = options.planTimeout;
      request.speedScale = options.speedScale;
      view.move = moveArm(arm, request, options, index, candidates[*pick].camera, stop);
      core::throwIfStopRequested(stop);
      if (view.move.success) {
        moved = true;
        view.chosen = static_cast<int>(*pick);
      } else {
        result.warnings.push_back("view " + std::to_string(index + 1) + ": candidate " + std::to_string(*pick) +
                                  " failed at " + view.move.stage + ": " + view.move.reason);
        candidates[*pick].reachable = false;
        candidates[*pick].why = view.move.reason;
      }
    }
    if (!moved) {
      result.warnings.push_back("view " + std::to_string(index + 1) +
                                ": no candidate could be reached; the scan ends with " +
                                std::to_string(result.views.size()) + " views");
      break;
    }
    progress.report(base + 0.8 / options.views, "capturing view " + std::to_string(index + 1));
    view.candidateList = std::move(candidates);
    capture(view);
  }
  progress.report(1.0, "captured " + std::to_string(result.views.size()) + " views");
  result.posterior = std::move(lastInterim);
  return result;
}

}  // namespace pomeseg::scan
