// pomeseg-sim-sr300-ros: the simulated SR300 behind ROS 1, as realsense2_camera presents a real
// one — colour, depth aligned to colour and CameraInfo — rendered where the arm's joint states
// (from pomeseg-sim-sawyer-ros or a robot) put the camera. For tests and for trying
// `pomeseg-cli scan --camera ros`. Options break it on purpose (encodings, stamps, no CameraInfo).
#include "engine/core/intrinsics.h"
#include "engine/io/data_paths.h"
#include "engine/robot/kinematics.h"
#include "engine/rosbridge/ros_client.h"
#include "engine/sim/scene_spec.h"
#include "engine/sim/sr300_simulator.h"
#include "engine/sim/trellis_generator.h"

#include <CLI/CLI.hpp>

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstring>
#include <iostream>
#include <thread>

namespace {

std::atomic<bool> running{true};
void onSignal(int /*signal*/) {
  running = false;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace pomeseg;
  CLI::App app{"pomeseg-sim-sr300-ros: the simulated SR300 behind ROS 1 (colour, aligned depth, CameraInfo)",
               "pomeseg-sim-sr300-ros"};
  std::string preset = "trellis-demo";
  std::uint64_t seed = 1;
  rosbridge::ImageTopics topics;
  std::string jointStates = "/robot/joint_states";
  double rate = 15.0;
  std::string depthEncoding = "16UC1";
  std::string colorEncoding = "rgb8";
  double depthSkew = 0.0;
  bool noCameraInfo = false;
  bool noNoise = false;
  double timeout = 10.0;
  auto* presetOption = app.add_option("--preset", preset, "Scene preset")->capture_default_str();
  app.add_option("--scene", preset, "A scene file instead of the preset")
      ->check(CLI::ExistingFile)
      ->excludes(presetOption);
  app.add_option("--seed", seed, "Scene seed")->capture_default_str();
  app.add_option("--color-topic", topics.color)->capture_default_str();
  app.add_option("--depth-topic", topics.depth)->capture_default_str();
  app.add_option("--info-topic", topics.info)->capture_default_str();
  app.add_option("--joint-states", jointStates, "Where the camera is: the arm's joint states")->capture_default_str();
  app.add_option("--rate", rate, "Frames per second (at most; rendering takes ~0.1 s)")->capture_default_str();
  app.add_option("--depth-encoding", depthEncoding, "16UC1 (mm, as realsense2_camera) or 32FC1 (m)")
      ->capture_default_str()
      ->check(CLI::IsMember({"16UC1", "32FC1", "mono8"}));
  app.add_option("--color-encoding", colorEncoding, "rgb8, bgr8 (or mono8: a broken camera)")
      ->capture_default_str()
      ->check(CLI::IsMember({"rgb8", "bgr8", "mono8"}));
  app.add_option("--depth-skew", depthSkew, "Offset of the depth stamps (s): out of sync on purpose")
      ->capture_default_str();
  app.add_flag("--no-camera-info", noCameraInfo, "Publish no CameraInfo (a broken driver)");
  app.add_flag("--no-noise", noNoise, "Ideal depth and colour (no sensor noise; the range limits still apply)");
  app.add_option("--timeout", timeout, "Seconds to wait for the ROS master")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  try {
    rosbridge::connectToRos("pomeseg_sim_sr300", timeout);
    const sim::SceneSpec spec = sim::loadScene(preset, io::datasetsDirectory(POMESEG_SOURCE_DATASETS_DIR));
    auto scene = std::make_shared<const sim::Scene>(sim::generateScene(spec, seed));
    const core::CameraIntrinsics k = core::sr300Intrinsics();
    sim::SensorNoise noise;
    noise.enabled = !noNoise;
    const sim::Sr300Simulator sensor(scene, k, noise);
    const auto& names = robot::SawyerModel::jointNames();
    const rosbridge::JointStateListener joints(jointStates, std::vector<std::string>(names.begin(), names.end()));
    rosbridge::ImagePublisher publisher(topics);
    rosbridge::RosCameraInfo info;
    info.topic = topics.info;
    info.width = k.width;
    info.height = k.height;
    info.k = {k.fx, 0.0, k.cx, 0.0, k.fy, k.cy, 0.0, 0.0, 1.0};
    info.distortionModel = "plumb_bob";
    info.distortion.assign(5, 0.0);
    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
    std::cout << "pomeseg-sim-sr300-ros: publishing " << topics.color << ", " << topics.depth << " ("
              << rosbridge::masterUri() << ")" << std::endl;
    std::uint64_t frame = 0;
    while (running && rosbridge::masterReachable()) {
      const auto started = std::chrono::steady_clock::now();
      std::vector<double> q;
      double age = 0.0;
      if (!joints.latest(q, age)) {
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
        continue;
      }
      const robot::JointVector jv(Eigen::Map<const robot::JointVector>(q.data()));
      const double stamp = rosbridge::rosNow();
      const sim::RenderedFrame rendered = sensor.render(robot::cameraPose(robot::SawyerModel{}, jv, {}), ++frame);
      rosbridge::RosImage color{topics.color, stamp, k.width, k.height, colorEncoding, 0, false, {}, {}};
      if (colorEncoding == "mono8") {
        color.step = static_cast<std::uint32_t>(k.width);
        color.data.resize(static_cast<std::size_t>(k.width) * k.height);
        for (std::size_t i = 0; i < color.data.size(); ++i) {
          color.data[i] = rendered.color.data[3 * i + 1];
        }
      } else {
        color.step = static_cast<std::uint32_t>(3 * k.width);
        color.data = rendered.color.data;
        if (colorEncoding == "bgr8") {
          for (std::size_t i = 0; i < color.data.size(); i += 3) {
            std::swap(color.data[i], color.data[i + 2]);
          }
        }
      }
      rosbridge::RosImage depth{topics.depth, stamp + depthSkew, k.width, k.height, depthEncoding, 0, false, {}, {}};
      const std::size_t n = rendered.depth.data.size();
      if (depthEncoding == "32FC1") {
        depth.step = static_cast<std::uint32_t>(4 * k.width);
        depth.data.resize(4 * n);
        for (std::size_t i = 0; i < n; ++i) {
          const float metres =
              rendered.depth.data[i] == 0 ? std::nanf("") : static_cast<float>(rendered.depth.data[i] * k.depthScale);
          std::memcpy(depth.data.data() + 4 * i, &metres, 4);
        }
      } else {  // 16UC1 in millimetres (or mono8: broken on purpose)
        const std::size_t bytes = depthEncoding == "mono8" ? 1 : 2;
        depth.step = static_cast<std::uint32_t>(bytes * k.width);
        depth.data.resize(bytes * n);
        for (std::size_t i = 0; i < n; ++i) {
          const auto mm = static_cast<std::uint16_t>(std::lround(rendered.depth.data[i] * k.depthScale * 1000.0));
          depth.data[bytes * i] = static_cast<std::uint8_t>(mm & 0xFF);
          if (bytes == 2) {
            depth.data[2 * i + 1] = static_cast<std::uint8_t>(mm >> 8);
          }
        }
      }
      publisher.publish(color, depth, noCameraInfo ? nullptr : &info);
      std::this_thread::sleep_until(started + std::chrono::duration<double>(1.0 / rate));
    }
    std::cerr << "pomeseg-sim-sr300-ros: " << (running ? "the ROS master went away" : "stopped") << '\n';
    return running ? 1 : 0;
  } catch (const rosbridge::RosError& e) {
    std::cerr << "pomeseg-sim-sr300-ros: " << e.what() << '\n';
  } catch (const std::exception& e) {
    std::cerr << "pomeseg-sim-sr300-ros: " << e.what() << '\n';
  }
  return 1;
}
