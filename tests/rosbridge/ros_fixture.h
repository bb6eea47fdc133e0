/// @brief RosTest: a real roscore on a free loopback port per test process, and the simulated Sawyer / SR300 nodes on
/// demand.
#pragma once

#include "tests/support/background_process.h"
#include "tests/support/run_process.h"
#include "tests/support/test_paths.h"

#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <memory>
#include <netinet/in.h>
#include <string>
#include <sys/socket.h>
#include <unistd.h>
#include <vector>

namespace pomeseg::test {

inline int freePort() {
  const int s = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = 0;
  (void)::bind(s, reinterpret_cast<sockaddr*>(&a), sizeof a);
  socklen_t len = sizeof a;
  (void)::getsockname(s, reinterpret_cast<sockaddr*>(&a), &len);
  const int port = ntohs(a.sin_port);
  ::close(s);
  return port;
}

/// A workcell file listing the trellis-demo scene's fixed obstacles (posts, wires, floor, wall), as a real cell's
/// file would list its own: written once per test process by `pomeseg-armd --write-workcell`.
inline std::string demoWorkcell() {
  static const TempDir dir;
  static const std::string path = [] {
    const std::string file = (dir / "workcell.json").string();
    const ProcessResult r = runProcess(program("pomeseg-armd"), {"--write-workcell", file}, std::chrono::seconds(60));
    EXPECT_EQ(r.exitCode, 0) << r.err;
    return file;
  }();
  return path;
}

/// roscore on a free loopback port for this test process (ROS_MASTER_URI, ROS_IP, ROS_HOME
/// set for it and its children); stopped (SIGINT: it takes rosmaster down) at the end.
class RosTest : public testing::Test {
 protected:
  void SetUp() override {
    port = freePort();
    uri = "http://127.0.0.1:" + std::to_string(port);
    ::setenv("ROS_MASTER_URI", uri.c_str(), 1);
    ::setenv("ROS_IP", "127.0.0.1", 1);
    ::setenv("ROS_HOME", home.path().c_str(), 1);
    master =
        std::make_unique<BackgroundProcess>("/usr/bin/roscore", std::vector<std::string>{"-p", std::to_string(port)});
  }
  void TearDown() override {
    camera.reset();
    sim.reset();
    if (master) {
      (void)master->kill(SIGINT);
    }
  }
  /// Starts the simulated Sawyer and waits until it serves.
  void startSimulatedSawyer(double realTime = 5.0) {
    sim = start("pomeseg-sim-sawyer-ros", {"--real-time", std::to_string(realTime)}, "serving");
  }
  /// Starts the simulated SR300 (rendering at the arm's joint states) with `extra` options.
  void startSimulatedCamera(const std::vector<std::string>& extra = {}) {
    camera.reset();
    camera = start("pomeseg-sim-sr300-ros", extra, "publishing");
  }
  /// A ROS program of this build, once it printed `ready` (a word of its first line).
  std::unique_ptr<BackgroundProcess> start(const std::string& name, std::vector<std::string> args,
                                           const std::string& ready) {
    args.insert(args.end(), {"--timeout", "30"});
    auto p = std::make_unique<BackgroundProcess>(program(name), args);
    const auto line = p->readLine(std::chrono::seconds(40));
    EXPECT_TRUE(line.has_value()) << name << " did not start";
    if (line) {
      EXPECT_NE(line->find(ready), std::string::npos) << *line;
    }
    return p;
  }
  TempDir home;
  int port = 0;
  std::string uri;
  std::unique_ptr<BackgroundProcess> master;
  std::unique_ptr<BackgroundProcess> sim;
  std::unique_ptr<BackgroundProcess> camera;
};

}  // namespace pomeseg::test
