// pomeseg-armd under a mixed load for a fixed time (60 s by default, POMESEG_ARMD_SOAK_SECONDS to change): the
// process's resident memory, open descriptors and threads must stay flat, and it must still answer at the end.
#include "engine/core/error.h"
#include "engine/devices/armd_client.h"
#include "engine/devices/armd_protocol.h"
#include "engine/robot/sawyer.h"
#include "tests/support/background_process.h"
#include "tests/support/test_paths.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace pomeseg::devices {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

/// What /proc says about a process at one moment.
struct ProcessSample {
  double seconds = 0.0;  ///< since the load started
  long rssKiB = 0;
  int fds = 0;
  int threads = 0;
};

long statusField(int pid, const std::string& field) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(field + ":", 0) == 0) {
      return std::strtol(line.c_str() + field.size() + 1, nullptr, 10);
    }
  }
  return -1;
}

ProcessSample sampleProcess(int pid, double seconds) {
  ProcessSample s;
  s.seconds = seconds;
  s.rssKiB = statusField(pid, "VmRSS");
  s.threads = static_cast<int>(statusField(pid, "Threads"));
  std::error_code ec;
  for (auto it = std::filesystem::directory_iterator("/proc/" + std::to_string(pid) + "/fd", ec);
       !ec && it != std::filesystem::directory_iterator(); it.increment(ec)) {
    ++s.fds;
  }
  return s;
}

double soakSeconds() {
  const char* text = std::getenv("POMESEG_ARMD_SOAK_SECONDS");
  return text != nullptr ? std::max(5.0, std::atof(text)) : 60.0;
}

/// Counts of what the clients saw; any "unexpected" entry fails the test with its text.
struct SoakCounts {
  std::atomic<long> states{0}, moves{0}, movesStopped{0}, movesBusy{0}, stops{0}, malformed{0}, reconnects{0};
  std::mutex mutex;
  std::vector<std::string> unexpected;
  void fail(const std::string& what) {
    const std::lock_guard lock(mutex);
    if (unexpected.size() < 20) {
      unexpected.push_back(what);
    }
  }
};

std::string framed(const std::string& json) {
  const auto n = static_cast<std::uint32_t>(json.size());
  return std::string{static_cast<char>(n >> 24U), static_cast<char>(n >> 16U), static_cast<char>(n >> 8U),
                     static_cast<char>(n)} +
         json;
}

/// Sends one malformed message of kind `k` on a fresh connection; the server must answer with an error or close.
void sendMalformed(const ArmdEndpoint& e, int k, SoakCounts& counts) {
  TcpSocket s = TcpSocket::connect(e.host, e.port, 2000ms);
  const std::vector<std::string> bad{
      framed("{\"type\":\"get_state\""),                             // not JSON
      framed("{\"type\":\"teleport\"}"),                             // unknown type
      framed("{\"type\":\"move\",\"joints\":[1,2,3]}"),              // wrong size
      framed("{\"type\":\"move\",\"joints\":[0,0,0,0,0,0,\"x\"]}"),  // wrong type
      framed("[1,2,3]"),                                             // not an object
      std::string("\xff\xff\xff\xff", 4),                            // far too large
      std::string("\x00\x00\x00\x40", 4) + "{\"type\":",             // truncated, then closed
  };
  const std::string& bytes = bad[static_cast<std::size_t>(k) % bad.size()];
  if (s.writeAll(bytes.data(), bytes.size(), Clock::now() + 1000ms) != IoStatus::Ok) {
    counts.fail("malformed: could not send");
    return;
  }
  if (k % static_cast<int>(bad.size()) == static_cast<int>(bad.size()) - 1) {
    ++counts.malformed;  // closing mid-message: nothing to read
    return;
  }
  std::string reply;
  const FrameStatus status = readArmdMessage(s, reply, kArmdDefaultMaxMessage, 3000ms, 3000ms);
  if (status != FrameStatus::Ok || nlohmann::json::parse(reply, nullptr, false).value("ok", true)) {
    counts.fail("malformed kind " + std::to_string(k % bad.size()) + ": no error reply (" + reply + ")");
    return;
  }
  ++counts.malformed;
}

TEST(ArmdSoak, EightClientsForAMinuteLeaveMemoryDescriptorsAndThreadsFlat) {
  const double duration = soakSeconds();
  test::BackgroundProcess armd(test::program("pomeseg-armd"),
                               {"--listen", "127.0.0.1:0", "--quiet", "--idle-timeout", "5"});
  const auto first = armd.readLine(20s);
  ASSERT_TRUE(first) << "pomeseg-armd did not start";
  const ArmdEndpoint endpoint{"127.0.0.1", std::stoi(first->substr(first->find("127.0.0.1:") + 10))};
  const ProcessSample before = sampleProcess(armd.pid(), 0.0);

  const robot::JointVector neutral = *robot::SawyerModel::namedPose("neutral");
  SoakCounts counts;
  std::atomic<bool> done{false};
  std::vector<std::jthread> clients;
  const auto every = [&](std::chrono::milliseconds period, auto body) {
    clients.emplace_back([&done, period, body]() mutable {
      auto next = Clock::now();
      for (int i = 0; !done; ++i) {
        body(i);
        next += period;
        std::this_thread::sleep_until(next);
      }
    });
  };
  // Three pollers at 50 Hz, each on its own connection.
  for (int p = 0; p < 3; ++p) {
    every(20ms, [&, client = std::make_shared<ArmdClient>(endpoint)](int) {
      try {
        const ArmState state = client->state();
        if (state.backend.empty()) {
          counts.fail("state without a backend");
        }
        ++counts.states;
      } catch (const std::exception& e) {
        counts.fail(std::string("state: ") + e.what());
      }
    });
  }
  // Two movers: small joint moves back and forth, planned and executed (the controller serialises them).
  for (int m = 0; m < 2; ++m) {
    every(0ms, [&, m, client = std::make_shared<ArmdClient>(endpoint)](int i) {
      MoveRequest request;
      robot::JointVector target = neutral;
      target[0] += (i % 2 == 0 ? 0.25 : -0.25) * (m == 0 ? 1.0 : 0.5);
      target[5] += i % 2 == 0 ? -0.15 : 0.15;
      request.joints = target;
      request.speedScale = 1.0;
      try {
        const MoveResult result = client->move(request);
        if (result.success) {
          ++counts.moves;
        } else if (result.reason.find("stopped") != std::string::npos ||
                   result.reason.find("preempted") != std::string::npos) {
          ++counts.movesStopped;
        } else if (result.reason.find("busy") != std::string::npos) {
          ++counts.movesBusy;  // the other mover's move is running: refused, as documented
          std::this_thread::sleep_for(20ms);
        } else {
          counts.fail("move " + result.stage + ": " + result.reason);
        }
      } catch (const std::exception& e) {
        counts.fail(std::string("move: ") + e.what());
      }
    });
  }
  // One client stops the arm twice a second.
  every(500ms, [&, client = std::make_shared<ArmdClient>(endpoint)](int) {
    try {
      client->stop();
      ++counts.stops;
    } catch (const std::exception& e) {
      counts.fail(std::string("stop: ") + e.what());
    }
  });
  // One sends malformed frames, each on a new connection, 20 a second.
  every(50ms, [&](int i) { sendMalformed(endpoint, i, counts); });
  // One reconnects: a new client, a ping, gone; 20 a second.
  every(50ms, [&](int) {
    try {
      ArmdClient client(endpoint);
      (void)client.ping();
      ++counts.reconnects;
    } catch (const std::exception& e) {
      counts.fail(std::string("reconnect: ") + e.what());
    }
  });

  std::vector<ProcessSample> samples;
  const auto start = Clock::now();
  while (Clock::now() - start < std::chrono::duration<double>(duration)) {
    std::this_thread::sleep_for(1s);
    samples.push_back(sampleProcess(armd.pid(), std::chrono::duration<double>(Clock::now() - start).count()));
  }
  done = true;
  clients.clear();  // joins; each client's connection closes with it

  // The server closes a client's socket within its 200 ms read tick of the client going away.
  ProcessSample after = sampleProcess(armd.pid(), duration);
  for (int i = 0; i < 50 && (after.fds > before.fds || after.threads > before.threads); ++i) {
    std::this_thread::sleep_for(100ms);
    after = sampleProcess(armd.pid(), duration);
  }
  ArmdClient last(endpoint);
  EXPECT_GT(last.ping(), 0.0) << "armd no longer answers";

  // Flat: the second half's peak resident memory within 8 MiB of the first half's peak (the first seconds fill
  // the allocator's arenas and the planners' caches); descriptors and threads bounded by the clients and back to
  // where they started once the clients are gone.
  ASSERT_GE(samples.size(), 4U);
  const auto half = samples.begin() + static_cast<std::ptrdiff_t>(samples.size() / 2);
  const auto peakRss = [](auto from, auto to) {
    return std::max_element(from, to, [](const auto& a, const auto& b) { return a.rssKiB < b.rssKiB; })->rssKiB;
  };
  const long firstHalfRss = peakRss(samples.begin(), half);
  const long secondHalfRss = peakRss(half, samples.end());
  const int peakFds =
      std::max_element(samples.begin(), samples.end(), [](const auto& a, const auto& b) { return a.fds < b.fds; })->fds;
  const int peakThreads = std::max_element(samples.begin(), samples.end(), [](const auto& a, const auto& b) {
                            return a.threads < b.threads;
                          })->threads;
  std::cout << "armd soak " << duration << " s: " << counts.states << " states, " << counts.moves << " moves ("
            << counts.movesStopped << " stopped, " << counts.movesBusy << " refused as busy), " << counts.stops
            << " stops, " << counts.malformed << " malformed, " << counts.reconnects << " reconnects; RSS KiB before "
            << before.rssKiB << ", first-half peak " << firstHalfRss << ", second-half peak " << secondHalfRss
            << ", after " << after.rssKiB << "; fds before " << before.fds << ", peak " << peakFds << ", after "
            << after.fds << "; threads before " << before.threads << ", peak " << peakThreads << ", after "
            << after.threads << std::endl;
  for (const auto& s : samples) {
    std::cout << "  t=" << s.seconds << " s rss=" << s.rssKiB << " KiB fds=" << s.fds << " threads=" << s.threads
              << '\n';
  }
  EXPECT_LE(secondHalfRss - firstHalfRss, 8 * 1024) << "resident memory grew";
  EXPECT_LE(peakFds, before.fds + 8 + 4) << "more descriptors than clients";
  EXPECT_LE(peakThreads, before.threads + 8 + 4) << "more threads than clients";
  EXPECT_EQ(after.fds, before.fds) << "descriptors left open";
  EXPECT_EQ(after.threads, before.threads) << "threads left behind";

  // Every kind of client made progress, and none saw anything unexpected.
  const double perSecond = 1.0 / duration;
  EXPECT_GT(counts.states * perSecond, 3 * 50 * 0.6) << "pollers well under 50 Hz";
  EXPECT_GT(counts.moves, 4);
  EXPECT_GT(counts.stops, duration);
  EXPECT_GT(counts.malformed * perSecond, 10.0);
  EXPECT_GT(counts.reconnects * perSecond, 10.0);
  const std::lock_guard lock(counts.mutex);
  for (const auto& what : counts.unexpected) {
    ADD_FAILURE() << what;
  }
}

}  // namespace
}  // namespace pomeseg::devices
