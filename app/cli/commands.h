/// @brief Registration of pomeseg-cli sub-commands; each lives in its own file.
#pragma once

#include <CLI/App.hpp>

#include <functional>

namespace pomeseg::cli {

/// What a sub-command runs once the command line is parsed; returns the exit status.
using CommandAction = std::function<int()>;

/// Adds `info FILE`.
void addInfoCommand(CLI::App& app, CommandAction& action);
/// Adds `simulate (--preset NAME | --scene FILE) --views N --seed S --out DIR`.
void addSimulateCommand(CLI::App& app, CommandAction& action);
/// Adds `scan`, `segment` and `config`.
void addScanCommands(CLI::App& app, CommandAction& action);
/// Adds `import-rgbd --color C --depth D --intrinsics K [--pose P] --out cloud.pcd`.
void addImportCommand(CLI::App& app, CommandAction& action);
/// Adds `import-bag --bag X.bag --out DIR` (RealSense recordings; needs the ROS build).
void addBagCommand(CLI::App& app, CommandAction& action);
/// Adds `evaluate --pred apples.json --gt scene_gt.json`.
void addEvaluateCommand(CLI::App& app, CommandAction& action);
/// Adds `export --run RUN --format semantickitti|pcd|ply|json --out PATH`.
void addExportCommand(CLI::App& app, CommandAction& action);
/// transfer-labels: one scan's labels proposed for another scan of the same trellis.
void addTransferLabelsCommand(CLI::App& app, CommandAction& action);
/// Adds `batch run|status|collect|slurm` (many recordings from one manifest, locally or on Slurm).
void addBatchCommand(CLI::App& app, CommandAction& action);
/// Adds `experiment fig4 --out DIR` and `experiment fig5 --out DIR`.
void addExperimentCommand(CLI::App& app, CommandAction& action);
/// Adds `bench pipeline` (later: gibbs, planners).
void addBenchCommand(CLI::App& app, CommandAction& action);
/// Adds `bench gibbs` under the bench command.
void addBenchGibbsCommand(CLI::App& bench, CommandAction& action);
void addBenchPlannersCommand(CLI::App& bench, CommandAction& action);
void addBenchViewsCommand(CLI::App& bench, CommandAction& action);
/// Adds `bench quality` (segmentation quality over many scenes, with confidence intervals).
void addBenchQualityCommand(CLI::App& bench, CommandAction& action);
/// Adds `color-stats` (HSV statistics of apple skin and the rest, real images beside simulated frames).
void addColorStatsCommand(CLI::App& app, CommandAction& action);
/// Adds `color-model train|evaluate|info` (colour models learned from labelled images, masks and clouds).
void addColorModelCommand(CLI::App& app, CommandAction& action);
/// Adds `calibrate hand-eye --session S --board B --out mount.json`.
void addCalibrateCommand(CLI::App& app, CommandAction& action);
/// Adds `robot fk Q0..Q6` and `robot ik --pose ...`.
void addRobotCommand(CLI::App& app, CommandAction& action);

}  // namespace pomeseg::cli
