// pomeseg-armd: the arm controller server — the paper's TCP front end in front of the (simulated) Sawyer.
#include "engine/core/error.h"
#include "engine/devices/arm_backend.h"
#include "engine/simrig/simulated_arm_backend.h"
#if defined(POMESEG_HAVE_ROS)
#include "engine/rosbridge/ros_arm_backend.h"
#endif
#include "engine/devices/armd_protocol.h"
#include "engine/devices/armd_server.h"
#include "engine/devices/motion_service.h"
#include "engine/io/data_paths.h"
#include "engine/io/json_file.h"
#include "engine/planning/workcell.h"
#include "engine/robot/mount_file.h"
#include "engine/sim/scene_spec.h"
#include "engine/sim/trellis_generator.h"
#include "engine/simrig/contact_check.h"
#include "engine/simrig/planning_scene_builder.h"

#include <CLI/CLI.hpp>

#include <csignal>
#include <iostream>
#include <memory>
#include <thread>

namespace {

std::stop_source& shutdownSource() {
  static std::stop_source source;
  return source;
}

extern "C" void onSignal(int /*signal*/) {
  shutdownSource().request_stop();
}

}  // namespace

int main(int argc, char** argv) {
  using namespace pomeseg;
  CLI::App app{
      "pomeseg-armd: the arm controller server. Length-prefixed JSON over TCP (see docs/planning.md):\n"
      "get_state, move (plan and execute to a camera pose or joints), stop, set_canopy, ping.",
      "pomeseg-armd"};
  app.set_version_flag("--version", std::string("pomeseg-armd ") + POMESEG_VERSION);
  std::string listen = "127.0.0.1:" + std::to_string(devices::kArmdDefaultPort);
  std::string tokenFile;
  std::string backend = "simulated";
  std::string preset = "trellis-demo";
  std::uint64_t seed = 1;
  double realTime = 0.0;
  int maxClients = 16;
  double idleTimeout = 60.0;
  double messageTimeout = 5.0;
  std::size_t maxMessage = devices::kArmdDefaultMaxMessage;
  bool quiet = false;
  app.add_option("--listen", listen, "HOST:PORT to listen on (port 0: any free port, printed at start)")
      ->capture_default_str();
  app.add_option("--token-file", tokenFile, "Require this shared secret (the file's first line) in every request");
#if defined(POMESEG_HAVE_ROS)
  const std::vector<std::string> backends{"simulated", "ros"};
#else
  const std::vector<std::string> backends{"simulated"};
#endif
  app.add_option("--backend", backend,
                 "The arm: simulated (the simulated Sawyer), ros (a Sawyer through the Intera SDK: ROS_MASTER_URI)")
      ->capture_default_str()
      ->check(CLI::IsMember(backends));
  std::string rosJointStates = "/robot/joint_states";
  std::string rosAction = "/robot/limb/right/follow_joint_trajectory";
  double rosTimeout = 5.0;
  app.add_option("--ros-joint-states", rosJointStates, "ros backend: the joint state topic")->capture_default_str();
  app.add_option("--ros-action", rosAction, "ros backend: the FollowJointTrajectory action")->capture_default_str();
  app.add_option("--ros-timeout", rosTimeout,
                 "ros backend: seconds to wait for the master, joint states and the action")
      ->capture_default_str()
      ->check(CLI::Range(0.1, 600.0));
  auto* presetOption = app.add_option("--preset", preset,
                                      "Simulated backend: the scene whose trellis (posts, wires), floor and wall are "
                                      "obstacles")
                           ->capture_default_str();
  app.add_option("--scene", preset, "Simulated backend: a scene file instead of the preset")
      ->check(CLI::ExistingFile)
      ->excludes(presetOption);
  app.add_option("--seed", seed, "Simulated backend: the scene's seed")->capture_default_str();
  app.add_option("--real-time", realTime,
                 "Simulated backend: pace motion at this factor of real time (0: as fast as possible)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 100.0));
  app.add_option("--max-clients", maxClients, "Concurrent connections")
      ->capture_default_str()
      ->check(CLI::Range(1, 1024));
  app.add_option("--idle-timeout", idleTimeout, "Close connections silent this long (s)")
      ->capture_default_str()
      ->check(CLI::Range(0.1, 86400.0));
  app.add_option("--message-timeout", messageTimeout, "A started message must complete within this (s)")
      ->capture_default_str()
      ->check(CLI::Range(0.05, 600.0));
  app.add_option("--max-message", maxMessage, "Largest message (bytes)")
      ->capture_default_str()
      ->check(CLI::Range(1024, 1 << 30));
  std::string workcell;
  std::string writeWorkcell;
  app.add_option(
      "--workcell", workcell,
      "The cell's fixed obstacles (docs/interfaces.md, 'Workcell file'); required by the ros backend, which "
      "never plans around a simulated scene. Simulated backend: replaces the scene's trellis, floor and wall");
  app.add_option(
      "--write-workcell", writeWorkcell,
      "Write the simulated scene's fixed obstacles as a workcell file to start a real cell's from, and exit");
  std::string mountFile;
  app.add_option("--mount", mountFile,
                 "Mount file: where the camera sits on the hand (pomeseg-cli calibrate hand-eye writes one; default: "
                 "the nominal bracket): the camera body it plans around and the poses it reports");
  app.add_flag("--quiet", quiet, "No log lines on stderr");
  app.failure_message([](const CLI::App* /*app*/, const CLI::Error& e) {
    return std::string("pomeseg-armd: ") + e.what() + " (see --help)\n";
  });
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    const devices::ArmdEndpoint endpoint = devices::ArmdEndpoint::parse(listen, "--listen");
    devices::ArmdServerOptions options;
    options.host = endpoint.host;
    options.port = endpoint.port;
    options.maxClients = maxClients;
    options.idleTimeout = std::chrono::milliseconds(static_cast<long long>(idleTimeout * 1000));
    options.messageTimeout = std::chrono::milliseconds(static_cast<long long>(messageTimeout * 1000));
    options.maxMessageBytes = maxMessage;
    if (!tokenFile.empty()) {
      options.token = devices::readTokenFile(tokenFile);
    }
    if (backend == "ros" && workcell.empty()) {
      throw core::InputError("--backend ros",
                             "needs --workcell FILE: a real robot plans only around its own cell's "
                             "obstacles, never a simulated scene's (pomeseg-armd --write-workcell "
                             "FILE writes one to start from)");
    }
    // The obstacles: the workcell file, or (simulated backend only) the simulated scene's trellis, floor and wall.
    planning::PlanningScene obstacles;
    std::string obstaclesFrom;
    if (!workcell.empty()) {
      obstacles = planning::readWorkcell(workcell);
      obstaclesFrom = "workcell " + workcell;
    } else {
      const sim::SceneSpec spec = sim::loadScene(preset, io::datasetsDirectory(POMESEG_SOURCE_DATASETS_DIR));
      obstacles = simrig::planningSceneOf(sim::generateScene(spec, seed), {.trueCanopy = false});
      obstaclesFrom = "scene '" + preset + "' seed " + std::to_string(seed);
    }
    if (!writeWorkcell.empty()) {
      io::writeJsonFile(writeWorkcell, planning::workcellToJson(obstacles));
      std::cout << "wrote " << writeWorkcell << " (" << obstacles.obstacles.size() << " obstacles from "
                << obstaclesFrom << ")" << std::endl;
      return 0;
    }
    devices::MotionOptions motion;
    std::string mountFrom = "nominal mount";
    if (!mountFile.empty()) {
      motion.mount = robot::readMountFile(mountFile).mount;
      mountFrom = "mount " + mountFile;
    }
    std::shared_ptr<devices::ArmBackend> arm;
    std::shared_ptr<simrig::ContactCheck> contacts;
    if (backend == "ros") {
#if defined(POMESEG_HAVE_ROS)
      rosbridge::RosArmOptions ros;
      ros.jointStatesTopic = rosJointStates;
      ros.actionName = rosAction;
      ros.connectTimeout = rosTimeout;
      arm = std::make_shared<rosbridge::RosArmBackend>(ros);
#endif
    } else {
      // Every executed move is checked against the simulated scene itself (canopy included), as in process.
      const sim::SceneSpec spec = sim::loadScene(preset, io::datasetsDirectory(POMESEG_SOURCE_DATASETS_DIR));
      contacts = std::make_shared<simrig::ContactCheck>(sim::generateScene(spec, seed));
      arm = std::make_shared<simrig::SimulatedArmBackend>(std::make_shared<sim::SimulatedArm>(), realTime, contacts);
    }
    auto controller = std::make_shared<devices::MotionService>(arm, std::move(obstacles), motion);
    devices::ArmdServer server(controller, options);
    if (!quiet) {
      server.setLog([](const std::string& line) { std::cerr << "pomeseg-armd: " << line << '\n'; });
    }
    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
    std::signal(SIGPIPE, SIG_IGN);
    std::cout << "pomeseg-armd listening on " << endpoint.host << ":" << server.port() << " (" << controller->describe()
              << ", obstacles from " << obstaclesFrom << ", " << mountFrom
              << (options.token.empty() ? "" : ", token required") << ")" << std::endl;
    server.serve(shutdownSource().get_token());
    const devices::ArmdServerStats stats = server.stats();
    if (!quiet) {
      std::cerr << "pomeseg-armd: stopped after " << stats.connections << " connections, " << stats.requests
                << " requests, " << stats.rejected << " rejected, " << stats.dropped << " dropped";
      if (contacts) {
        const simrig::ContactCounts c = contacts->counts();
        std::cerr << "; " << c.moves << " executed moves checked against the simulated scene: " << c.fixedContacts
                  << " touched a fixed obstacle, " << c.canopyContacts << " the canopy";
      }
      std::cerr << '\n';
    }
    return 0;
  } catch (const core::InputError& e) {
    std::cerr << "pomeseg-armd: " << e.what() << '\n';
  } catch (const std::exception& e) {
    std::cerr << "pomeseg-armd: internal error: " << e.what() << '\n';
  }
  return 1;
}
