#include "widgets/window/scene_jobs.h"

#include "engine/core/error.h"
#include "engine/io/cloud_reader.h"
#include "engine/perception/scan_pipeline.h"
#include "engine/sim/session_simulation.h"
#include "engine/simrig/first_snapshot.h"
#include "widgets/window/cloud_figures.h"

#include <QFileInfo>

namespace pomeseg::widgets {
namespace {

/// What the view adds per point of an opened cloud (its VTK arrays, colours and moving-camera subset): 33 bytes
/// measured at 20 M points (docs/reliability.md), with a margin.
constexpr std::uint64_t kViewBytesPerPoint = 36;

void addBounds(LoadedScene& scene, const core::PointCloud& cloud) {
  const auto b = cloud.bounds();
  scene.info.append({QObject::tr("Min"), formatVector(b.min)});
  scene.info.append({QObject::tr("Max"), formatVector(b.max)});
  scene.info.append({QObject::tr("Extent"), formatVector(b.extent())});
}

}  // namespace

LoadedScene loadCloudFile(const QString& path) {
  LoadedScene scene;
  scene.source = path;
  scene.title = QFileInfo(path).fileName();
  try {
    io::CloudReadOptions options;
    options.extraBytesPerPoint = kViewBytesPerPoint;
    auto loaded = std::make_shared<const io::LoadedCloud>(io::readCloud(path.toStdString(), options));
    const auto& info = loaded->info;
    // Organised sensor clouds are in the camera optical frame (y down); maps are z-up.
    scene.up = info.height > 1 ? UpAxis::MinusY : UpAxis::PlusZ;
    scene.info.append({QObject::tr("File"), QString::fromStdString(info.path.filename().string())});
    scene.info.append({QObject::tr("Format"), QStringLiteral("%1 (%2)").arg(io::formatName(info.format),
                                                                            QString::fromStdString(info.encoding))});
    scene.info.append(
        {QObject::tr("Points"),
         formatCount(info.points) +
             (info.height > 1 ? QObject::tr(" (organised %1 × %2)").arg(info.width).arg(info.height) : QString())});
    scene.info.append({QObject::tr("Shown"), formatCount(loaded->cloud.size())});
    if (loaded->nonFinitePoints > 0) {
      scene.info.append({QObject::tr("NaN / infinite"), formatCount(loaded->nonFinitePoints)});
    }
    QStringList fields;
    for (const auto& f : info.fields) {
      fields << QString::fromStdString(f.name);
    }
    scene.info.append({QObject::tr("Fields"), fields.join(QLatin1Char(' '))});
    addBounds(scene, loaded->cloud);
    for (const auto& w : loaded->warnings) {
      scene.warnings << QString::fromStdString(w);
    }
    // Share the cloud without copying: the aliasing pointer keeps the LoadedCloud alive.
    scene.cloud = std::shared_ptr<const core::PointCloud>(loaded, &loaded->cloud);
  } catch (const core::InputError& e) {
    scene.error = QString::fromStdString(e.what());
  } catch (const std::bad_alloc&) {
    scene.error = path + QObject::tr(": not enough memory to load this file");
  } catch (const std::exception& e) {
    scene.error = path + QStringLiteral(": ") + QString::fromStdString(e.what());
  }
  return scene;
}

LoadedScene simulateDemo(const DemoOptions& options, const std::filesystem::path& datasets,
                         const core::Progress& progress, const std::stop_token& stop) {
  LoadedScene scene;
  scene.source = QObject::tr("simulated %1 (seed %2)").arg(options.preset).arg(options.seed);
  scene.title = QObject::tr("%1 (simulated)").arg(options.preset);
  try {
    const sim::SceneSpec spec = sim::loadScene(options.preset.toStdString(), datasets);
    sim::SimulationOptions simOptions;
    simOptions.views = options.views;
    simOptions.seed = options.seed;
    const sim::SimulatedSession session =
        simrig::simulateAimedSession(spec, simOptions, progress.subStage("simulating", 0.0, 0.5), stop);
    perception::PipelineConfig config = perception::defaultPipelineConfig();
    config.mapVoxel = options.voxelSize;
    config.supervoxelsEnabled = false;  // the view shows the registered map; segmentation runs elsewhere
    perception::ScanPipeline pipeline(config);
    std::size_t raw = 0;
    for (const sim::SimulatedView& view : session.views) {
      core::throwIfStopRequested(stop);
      progress.report(0.5 + 0.4 * view.index / static_cast<double>(session.views.size()),
                      "registering view " + std::to_string(view.index + 1));
      raw += pipeline.addView(sim::frameOf(view, simOptions.intrinsics), stop).rawPoints;
    }
    const perception::PipelineResult result = pipeline.finish(progress.subStage("merging", 0.9, 1.0), stop);
    auto cloud = std::make_shared<core::PointCloud>(result.mapFull);
    int visible = 0;
    for (const double f : session.visibleFractions) {
      visible += f >= 0.25 ? 1 : 0;
    }
    scene.info.append({QObject::tr("Scene"), QString::fromStdString(spec.name)});
    scene.info.append({QObject::tr("Seed"), QString::number(options.seed)});
    scene.info.append({QObject::tr("Views"), QString::number(session.views.size())});
    scene.info.append({QObject::tr("Apples"),
                       QObject::tr("%1 (%2 at least 25% visible)").arg(session.scene->apples.size()).arg(visible)});
    scene.info.append({QObject::tr("Objects"), formatCount(session.scene->objects.size())});
    scene.info.append({QObject::tr("Depth points"), formatCount(raw)});
    scene.info.append(
        {QObject::tr("Map points"),
         QObject::tr("%1 (%2 mm voxels)").arg(formatCount(cloud->size())).arg(options.voxelSize * 1000.0)});
    scene.info.append({QObject::tr("Fields"), QStringLiteral("x y z rgb label view")});
    scene.info.append({QObject::tr("Registration"), QObject::tr("%1 of %2 views refined by ICP")
                                                        .arg(result.summary.accepted)
                                                        .arg(result.summary.views > 0 ? result.summary.views - 1 : 0)});
    scene.info.append(
        {QObject::tr("Pose error"), QObject::tr("arm %1 mm → %2 mm (%3 mm relative)")
                                        .arg(result.summary.medianPrior.translation * 1000.0, 0, 'f', 1)
                                        .arg(result.summary.medianFinal.translation * 1000.0, 0, 'f', 1)
                                        .arg(result.summary.medianAligned.translation * 1000.0, 0, 'f', 1)});
    for (const auto& w : result.warnings) {
      scene.warnings << QString::fromStdString(w);
    }
    addBounds(scene, *cloud);
    for (const auto& w : session.warnings) {
      scene.warnings << QString::fromStdString(w);
    }
    scene.cloud = std::move(cloud);
  } catch (const core::Cancelled&) {
    scene.error = QObject::tr("simulation cancelled");
  } catch (const core::InputError& e) {
    scene.error = QString::fromStdString(e.what());
  } catch (const std::exception& e) {
    scene.error = QObject::tr("simulation failed: %1").arg(QString::fromStdString(e.what()));
  }
  return scene;
}

}  // namespace pomeseg::widgets
