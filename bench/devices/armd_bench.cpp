// pomeseg-armd's requests per second and latency percentiles over loopback TCP, against the simulated Sawyer behind
// the trellis-demo scene's obstacles (as `pomeseg-armd` serves by default): ping (the protocol's floor, the
// reference in the same run), get_state from 1 and 8 clients, and a planned and executed joint move, with the same
// move made in process (no server) as its reference.
// Run: pomeseg-bench-armd [--benchmark_format=json]
#include "engine/devices/armd_client.h"
#include "engine/devices/armd_server.h"
#include "engine/devices/motion_service.h"
#include "engine/io/data_paths.h"
#include "engine/robot/sawyer.h"
#include "engine/sim/scene_spec.h"
#include "engine/sim/trellis_generator.h"
#include "engine/simrig/planning_scene_builder.h"
#include "engine/simrig/simulated_arm_backend.h"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace {

using namespace pomeseg;
using Clock = std::chrono::steady_clock;

/// The simulated arm and its motion service, as pomeseg-armd builds them for the trellis-demo preset, seed 1.
std::shared_ptr<devices::MotionService> makeController() {
  const sim::SceneSpec spec = sim::loadScene("trellis-demo", io::datasetsDirectory(POMESEG_SOURCE_DATASETS_DIR));
  auto obstacles = simrig::planningSceneOf(sim::generateScene(spec, 1), {.trueCanopy = false});
  auto backend = std::make_shared<simrig::SimulatedArmBackend>(std::make_shared<sim::SimulatedArm>(), 0.0);
  return std::make_shared<devices::MotionService>(backend, std::move(obstacles));
}

/// One server on a free loopback port for the whole run, serving on its own thread.
struct Server {
  Server() : controller(makeController()) {
    devices::ArmdServerOptions options;
    options.port = 0;
    server = std::make_unique<devices::ArmdServer>(controller, options);
    thread = std::jthread([this](const std::stop_token& st) { server->serve(st); });
  }
  [[nodiscard]] devices::ArmdEndpoint endpoint() const { return {"127.0.0.1", server->port()}; }
  std::shared_ptr<devices::MotionService> controller;
  std::unique_ptr<devices::ArmdServer> server;
  std::jthread thread;
};

Server& server() {
  static Server s;
  return s;
}

/// Latencies of one benchmark across its threads; reported as percentiles by thread 0 once every thread added its own.
/// Threading: add() and report() from the benchmark's threads.
class Latencies {
 public:
  void add(const std::vector<double>& ms) {
    const std::lock_guard lock(mutex_);
    all_.insert(all_.end(), ms.begin(), ms.end());
    ++added_;
    allAdded_.notify_all();
  }
  void report(benchmark::State& state) {
    std::unique_lock lock(mutex_);
    allAdded_.wait(lock, [&] { return added_ >= state.threads(); });
    added_ = 0;
    std::sort(all_.begin(), all_.end());
    const auto at = [this](double q) {
      return all_.empty() ? 0.0 : all_[static_cast<std::size_t>(q * static_cast<double>(all_.size() - 1))];
    };
    state.counters["p50_ms"] = at(0.50);
    state.counters["p90_ms"] = at(0.90);
    state.counters["p99_ms"] = at(0.99);
    state.counters["max_ms"] = at(1.0);
    all_.clear();
  }

 private:
  std::mutex mutex_;
  std::condition_variable allAdded_;
  int added_ = 0;
  std::vector<double> all_;
};

double msSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

/// Runs `request` (it returns "" or what went wrong) once per iteration on this thread's own client; requests/s over
/// all threads, latency percentiles.
template <typename Request>
void measureRequests(benchmark::State& state, Latencies& latencies, Request request) {
  devices::ArmdClient client(server().endpoint());
  (void)client.ping();  // connected before the clock starts
  std::vector<double> ms;
  std::string error;
  for (auto _ : state) {
    const auto start = Clock::now();
    error = request(client);
    ms.push_back(msSince(start));
    if (!error.empty()) {
      state.SkipWithError(error.c_str());
      break;
    }
  }
  latencies.add(ms);
  state.counters["requests_per_s"] = benchmark::Counter(static_cast<double>(ms.size()), benchmark::Counter::kIsRate);
  if (state.thread_index() == 0) {
    latencies.report(state);
  }
}

void BM_ArmdPing(benchmark::State& state) {
  static Latencies latencies;
  measureRequests(state, latencies, [](devices::ArmdClient& c) {
    benchmark::DoNotOptimize(c.ping());
    return std::string();
  });
}
BENCHMARK(BM_ArmdPing)->UseRealTime()->Unit(benchmark::kMicrosecond);

void BM_ArmdGetState(benchmark::State& state) {
  static Latencies latencies;
  measureRequests(state, latencies, [](devices::ArmdClient& c) {
    benchmark::DoNotOptimize(c.state());
    return std::string();
  });
}
BENCHMARK(BM_ArmdGetState)->UseRealTime()->Unit(benchmark::kMicrosecond)->Threads(1)->Threads(8);

/// Back and forth between two joint targets near the neutral pose; the i-th move's target.
devices::MoveRequest moveNumber(long i) {
  robot::JointVector target = *robot::SawyerModel::namedPose("neutral");
  target[0] += i % 2 == 0 ? 0.3 : -0.3;
  target[5] += i % 2 == 0 ? -0.2 : 0.2;
  devices::MoveRequest request;
  request.joints = target;
  request.speedScale = 1.0;
  return request;
}

void BM_ArmdPlannedMove(benchmark::State& state) {
  static Latencies latencies;
  long i = 0;
  measureRequests(state, latencies, [&i](devices::ArmdClient& c) {
    const devices::MoveResult result = c.move(moveNumber(i++));
    return result.success ? std::string() : "move failed: " + result.stage + ": " + result.reason;
  });
}
BENCHMARK(BM_ArmdPlannedMove)->UseRealTime()->Unit(benchmark::kMillisecond);

/// The reference for the move: the same moves through the motion service in process, without the server.
void BM_InProcessPlannedMove(benchmark::State& state) {
  const auto controller = makeController();
  long i = 0;
  std::vector<double> ms;
  for (auto _ : state) {
    const auto start = Clock::now();
    const devices::MoveResult result = controller->move(moveNumber(i++));
    ms.push_back(msSince(start));
    if (!result.success) {
      state.SkipWithError(("move failed: " + result.stage + ": " + result.reason).c_str());
      return;
    }
  }
  Latencies latencies;
  latencies.add(ms);
  latencies.report(state);
}
BENCHMARK(BM_InProcessPlannedMove)->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
