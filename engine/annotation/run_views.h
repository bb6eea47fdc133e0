/// @brief A run's views for label propagation: the session's depth with the run's registered poses, the instances'
/// spheres and the apples' attributes.
#pragma once

#include "engine/annotation/training_export.h"
#include "engine/annotation/view_masks.h"
#include "engine/core/point_labels.h"
#include "engine/core/progress.h"

#include <filesystem>
#include <map>
#include <optional>
#include <stop_token>
#include <utility>
#include <vector>

namespace pomeseg::annotation {

/// The session a run was made from (report.json input.session), or `session` when given. Throws core::InputError
/// when neither names one (an active scan without --save-session keeps no frames).
[[nodiscard]] std::filesystem::path sessionOfRun(const std::filesystem::path& run,
                                                 const std::filesystem::path& session = {});

/// The registered camera pose (in the map's frame) of every view the run used (report.json views[]), with its index.
/// Throws core::InputError naming report.json when it has no views or a view has a malformed pose.
[[nodiscard]] std::vector<std::pair<int, core::Pose>> runCameraPoses(const std::filesystem::path& run);

/// Every view the run used (report.json views[], used, with its registered pose in the map's frame) with the session
/// frame of the same index: its depth and intrinsics; `colorFiles` gets each view's colour image path relative to the
/// session. Throws core::InputError naming the file at fault (no report, a view the session lacks, a bad pose).
[[nodiscard]] std::vector<CapturedView> runViews(const std::filesystem::path& run, const std::filesystem::path& session,
                                                 std::vector<std::string>* colorFiles = nullptr);

/// One sphere per instance of a "things" class (fitInstanceSpheres of the labelled points), for the amodal masks.
[[nodiscard]] std::vector<InstanceShape> instanceShapes(const core::PointCloud& map, const core::PointLabels& labels,
                                                        const core::ClassTable& table);

/// The run's apples.json as attributes by instance id (apple id + 1, as the point-estimate labels number them);
/// empty when the run has no apples.json.
[[nodiscard]] std::map<std::uint16_t, FruitAttributes> runFruitAttributes(const std::filesystem::path& run);

/// What an export of a run's training data did.
struct TrainingExport {
  std::filesystem::path session;
  std::size_t views = 0;
  std::size_t instanceViews = 0;  ///< (instance, view) pairs with a visible or amodal mask
  std::vector<std::filesystem::path> files;
  double seconds = 0.0;
};

/// The run's labels — `labels` when given (one per point of map.pcd or of map_full.pcd, the map before the colour
/// filter, e.g. labelled in the annotation tool), else its point estimate — propagated to every view of its session
/// (sessionOfRun(run, session)) and written as `format` under `out`. Reports a step per view; throws core::InputError
/// (naming the file or the mismatch) and core::Cancelled.
TrainingExport exportRunTrainingData(const std::filesystem::path& run, const std::filesystem::path& session,
                                     const std::optional<core::PointLabels>& labels, TrainingFormat format,
                                     const std::filesystem::path& out, const core::ClassTable& table,
                                     const core::Progress& progress = {}, const std::stop_token& stop = {});

}  // namespace pomeseg::annotation
