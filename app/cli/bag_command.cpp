// pomeseg-cli import-bag: a RealSense .bag recording (ROS 1 bag) to a session folder.
#include "app/cli/bag_session.h"
#include "app/cli/cli_output.h"
#include "app/cli/commands.h"
#include "engine/core/error.h"

#include <nlohmann/json.hpp>

#include <iostream>
#include <memory>

namespace pomeseg::cli {

void addBagCommand(CLI::App& app, CommandAction& action) {
  struct Options {
    std::string bag;
    std::string out;
    BagSessionOptions session;
    bool overwrite = false;
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "import-bag",
      "A RealSense .bag recording (RealSense Viewer / librealsense, or rosbag record of realsense2_camera) "
      "to a session folder: depth aligned to colour, poses from the arm's joint states when recorded");
  cmd->add_option("--bag", o->bag, "The recording")->required();
  cmd->add_option("--out", o->out, "Session folder to write")->required();
  cmd->add_option("--every", o->session.every, "Keep every n-th frame")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--max-frames", o->session.maxFrames, "At most this many frames (0: all)")
      ->capture_default_str()
      ->check(CLI::Range(0, 1000000));
  cmd->add_option("--sync-ms", o->session.syncMs,
                  "Largest depth / colour stamp difference of a frame (ms; 0: automatic, 20 ms or 3/4 of the slower "
                  "stream's frame interval)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1000.0));
  cmd->add_option("--depth-units", o->session.depthUnits,
                  "Metres per raw depth unit (0: the recorded Depth Units option; else the SR300's 0.000124986647)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_flag("--overwrite", o->overwrite, "Replace a session already in --out");
  cmd->add_flag("--json", o->json, "Print one JSON summary object");
  cmd->callback([o, &action] {
    action = [o] {
      const nlohmann::json summary = importBagSession(o->bag, o->out, o->session, o->overwrite);
      for (const auto& w : summary["warnings"]) {
        printWarning(w.get<std::string>());
      }
      if (o->json) {
        std::cout << summary.dump() << '\n';
      } else {
        std::cout << "wrote " << o->out << ": " << summary["frames"] << " frames (" << summary["with_pose"]
                  << " with poses) from " << o->bag << '\n';
      }
      return 0;
    };
  });
}

}  // namespace pomeseg::cli
