// pomeseg-cli import-rgbd: one RGB-D frame (depth + aligned colour + intrinsics.json) to a point cloud.
#include "app/cli/cli_output.h"
#include "app/cli/commands.h"
#include "engine/core/error.h"
#include "engine/io/cloud_writer.h"
#include "engine/io/image_io.h"
#include "engine/io/json_file.h"
#include "engine/perception/back_projection.h"
#include "engine/session/session.h"

#include <nlohmann/json.hpp>

#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <sstream>

namespace pomeseg::cli {
namespace {

struct ImportOptions {
  std::string color;
  std::string depth;
  std::string intrinsics;
  std::string pose;
  std::string labels;
  std::string out;
  double minDepth = 0.0;
  double maxDepth = std::numeric_limits<double>::infinity();
  bool ascii = false;
  bool json = false;
};

core::CameraIntrinsics readIntrinsics(const std::string& path) {
  return session::intrinsicsFromJson(io::readJsonFile(path), path);
}

}  // namespace

void addImportCommand(CLI::App& app, CommandAction& action) {
  auto o = std::make_shared<ImportOptions>();
  CLI::App* cmd = app.add_subcommand(
      "import-rgbd", "Back-project one RGB-D frame (any camera, given intrinsics.json) to a PCD/PLY cloud");
  cmd->add_option("--color", o->color,
                  "Colour image aligned to the depth (8-bit PNG/JPEG); without it the cloud has no colour");
  cmd->add_option("--depth", o->depth,
                  "Depth image: 16-bit PNG in depth_scale units, or 32-bit float TIFF/EXR/PFM in metres")
      ->required();
  cmd->add_option("--intrinsics", o->intrinsics,
                  "intrinsics.json: width, height, fx, fy, cx, cy, depth_scale [, distortion]")
      ->required();
  cmd->add_option("--pose", o->pose, "Camera pose in base \"tx ty tz qx qy qz qw\" (default: camera frame)");
  cmd->add_option("--labels", o->labels, "16-bit instance label image (becomes the 'label' field)");
  cmd->add_option("--min-depth", o->minDepth, "Drop nearer points (m)");
  cmd->add_option("--max-depth", o->maxDepth, "Drop farther points (m)");
  cmd->add_option("--out", o->out, "Output cloud (.pcd or .ply)")->required();
  cmd->add_flag("--ascii", o->ascii, "Write ascii instead of binary");
  cmd->add_flag("--json", o->json, "Print one JSON summary object");
  cmd->callback([o, &action] {
    action = [o] {
      const core::CameraIntrinsics k = readIntrinsics(o->intrinsics);
      std::optional<core::Pose> pose;
      if (!o->pose.empty()) {
        pose = core::parseTum(o->pose);
        if (!pose) {
          throw core::InputError(
              "--pose",
              "expected 7 finite numbers \"tx ty tz qx qy qz qw\" with a unit quaternion, got '" + o->pose + "'");
        }
      }
      std::optional<core::ImageRgb8> color;
      if (!o->color.empty()) {
        color = io::readColorImage(o->color);
      }
      std::optional<core::ImageU16> labels;
      if (!o->labels.empty()) {
        labels = io::readU16Image(o->labels);
      }
      const perception::PixelRays rays(k);
      perception::BackProjectionOptions options;
      options.minDepth = o->minDepth;
      options.maxDepth = o->maxDepth;
      const auto sizeCheck = [&](auto& image, const std::string& file) {
        if (image.width != k.width || image.height != k.height) {
          throw core::InputError(file, std::to_string(image.width) + " x " + std::to_string(image.height) +
                                           " pixels, " + o->intrinsics + " says " + std::to_string(k.width) + " x " +
                                           std::to_string(k.height));
        }
      };
      core::PointCloud cloud;
      std::size_t pixels = 0;
      if (io::isFloatImage(o->depth)) {
        const core::ImageF32 depth = io::readF32Image(o->depth);
        sizeCheck(depth, o->depth);
        pixels = depth.pixels();
        if (color) {
          sizeCheck(*color, o->color);
        }
        cloud = perception::backProject(depth, color ? &*color : nullptr, rays, pose, labels ? &*labels : nullptr, -1,
                                        options);
      } else {
        const core::ImageU16 depth = io::readU16Image(o->depth);
        sizeCheck(depth, o->depth);
        pixels = depth.pixels();
        if (color) {
          sizeCheck(*color, o->color);
        }
        cloud = perception::backProject(depth, color ? &*color : nullptr, rays, pose, labels ? &*labels : nullptr, -1,
                                        options);
      }
      if (cloud.empty()) {
        printWarning(o->depth + ": no pixel has a valid depth in range; writing an empty cloud");
      }
      io::writeCloud(o->out, cloud, o->ascii ? io::CloudEncoding::Ascii : io::CloudEncoding::Binary);
      if (o->json) {
        printJsonLine({{"out", o->out},
                       {"points", cloud.size()},
                       {"pixels", pixels},
                       {"has_color", cloud.hasColors()},
                       {"frame", pose ? "base" : "camera"}});
      } else {
        std::cout << "wrote " << o->out << ": " << cloud.size() << " points from " << pixels << " pixels ("
                  << (pose ? "base" : "camera") << " frame" << (cloud.hasColors() ? ", with colour" : "") << ")\n";
      }
      return 0;
    };
  });
}

}  // namespace pomeseg::cli
