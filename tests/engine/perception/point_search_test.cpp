// The parallel loops: every index visited exactly once on several workers, few uneven items spread over workers,
// and empty or single-item ranges.
#include "engine/perception/point_search.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <set>
#include <thread>
#include <vector>

namespace pomeseg::perception {
namespace {

TEST(ParallelForEachItem, VisitsEveryItemOnceWhateverTheWorkerCount) {
  for (const int threads : {0, 1, 2, 5}) {
    for (const std::size_t n : {std::size_t{0}, std::size_t{1}, std::size_t{3}, std::size_t{37}}) {
      std::vector<std::atomic<int>> visits(n);
      parallelForEachItem(n, threads, [&](std::size_t i) { ++visits[i]; });
      for (std::size_t i = 0; i < n; ++i) {
        EXPECT_EQ(visits[i].load(), 1) << "item " << i << " of " << n << ", threads " << threads;
      }
    }
  }
}

TEST(ParallelForEachItem, FewItemsRunOnSeveralWorkers) {
  // parallelFor keeps fewer than 256 items on one worker; this one hands each item to the next free worker, so two
  // items asked for on two workers run at once: each waits (up to 10 s, so a serial loop fails instead of hanging)
  // until the other has started.
  std::mutex lock;
  std::set<std::thread::id> workers;
  std::atomic<int> started{0};
  std::atomic<bool> overlapped{true};
  parallelForEachItem(2, 2, [&](std::size_t) {
    ++started;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (started.load() < 2) {
      if (std::chrono::steady_clock::now() > deadline) {
        overlapped = false;
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    const std::lock_guard guard(lock);
    workers.insert(std::this_thread::get_id());
  });
  EXPECT_TRUE(overlapped.load()) << "the two items ran one after the other";
  EXPECT_EQ(workers.size(), 2U);
}

TEST(ParallelFor, CoversTheRangeInContiguousBlocks) {
  const std::size_t n = 5000;
  std::vector<std::atomic<int>> visits(n);
  std::atomic<int> blocks{0};
  parallelFor(n, 2, [&](std::size_t begin, std::size_t end, int /*worker*/) {
    ++blocks;
    for (std::size_t i = begin; i < end; ++i) {
      ++visits[i];
    }
  });
  for (std::size_t i = 0; i < n; ++i) {
    ASSERT_EQ(visits[i].load(), 1) << "index " << i;
  }
  EXPECT_GE(blocks.load(), 1);
}

}  // namespace
}  // namespace pomeseg::perception
