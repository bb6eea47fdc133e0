// pomeseg-cli batch killed at random moments, 200 times: after every SIGKILL each item on disk is whole (its record
// says done and its run equals an uninterrupted batch's) and every item published before is still there; then one
// run completes the batch to the uninterrupted one. Its own program, for its own time limit.
#include "tests/app/cli/batch_test_helpers.h"
#include "tests/support/background_process.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <set>
#include <thread>
namespace pomeseg::test {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

/// How many SIGKILLs the random-kill test lands (POMESEG_BATCH_KILLS, default 200).
int batchKills() {
  const char* value = std::getenv("POMESEG_BATCH_KILLS");
  return value != nullptr ? std::max(1, std::atoi(value)) : 200;
}

/// Every item folder of `out` (hidden partial folders aside) is whole: its record says done and its run equals the
/// uninterrupted batch's; and every item in `published` (those seen before) is still there, an old version or a new
/// one. Adds the items found to `published`; returns their number, or -1 with a test failure.
int checkItemsWhole(const fs::path& out, const fs::path& reference, int kill, std::set<std::string>& published) {
  for (const std::string& id : published) {
    if (!fs::exists(out / "items" / id)) {
      ADD_FAILURE() << "after kill " << kill << ": item " << id << ", published before, is gone";
      return -1;
    }
  }
  if (!fs::exists(out / "items")) {
    return 0;
  }
  int items = 0;
  for (const auto& entry : fs::directory_iterator(out / "items")) {
    const std::string id = entry.path().filename().string();
    if (id.front() == '.') {
      continue;  // a partial item (or an item moved aside while it was replaced): never shown as an item
    }
    json provenance;
    try {
      provenance = json::parse(readBytes(entry.path() / "provenance.json"));
    } catch (const std::exception& e) {
      ADD_FAILURE() << "after kill " << kill << ": item " << id << " has no whole record: " << e.what();
      return -1;
    }
    const std::string differences = compareFolders(reference / "items" / id / "run", entry.path() / "run");
    if (provenance.value("status", "") != "done" || !differences.empty()) {
      ADD_FAILURE() << "after kill " << kill << ": item " << id << " is not whole: " << provenance.dump() << "\n"
                    << differences;
      return -1;
    }
    ++items;
    published.insert(id);
  }
  return items;
}

TEST(LocalBatch, RandomKillsNeverLeaveAHalfItemAndTheResumedBatchEqualsAnUninterruptedOne) {
  const TempDir dir;
  // Three items, two at a time: one waits for a job, so kills also land between items.
  const std::vector<SessionSpec> specs = {
      {"apple-11", "single-apple", 1, 11}, {"apple-12", "single-apple", 1, 12}, {"apple-13", "single-apple", 1, 13}};
  ASSERT_TRUE(writeSessionManifest(dir.path(), specs, "scan"));
  const std::string manifest = (dir / "manifest.csv").string();
  const fs::path reference = dir / "reference";
  const auto start = std::chrono::steady_clock::now();
  ASSERT_EQ(runCli({"batch", "run", manifest, "--out", reference.string(), "--jobs", "2", "--quiet"}).exitCode, 0);
  const auto whole = std::chrono::steady_clock::now() - start;

  // SIGKILL at a moment drawn uniformly over 1.2 times an uninterrupted run. Three runs in four (and every run after
  // one that finished before its kill) have --force, so that kills land while done items are being replaced; the
  // others resume what the last kill left.
  const fs::path out = dir / "killed";
  const int kills = batchKills();
  std::mt19937 rng(11);
  std::uniform_int_distribution<long> delay(
      0, std::chrono::duration_cast<std::chrono::microseconds>(whole).count() * 6 / 5);
  int landed = 0;
  int finishedFirst = 0;
  int withPartial = 0;
  int itemsSeen = 0;
  std::set<std::string> published;
  bool force = false;
  std::uniform_int_distribution<int> coin(0, 3);
  for (int attempt = 0; landed < kills && attempt < 3 * kills; ++attempt) {
    std::vector<std::string> args = {"batch", "run", manifest, "--out", out.string(), "--jobs", "2", "--quiet"};
    if (force) {
      args.emplace_back("--force");
    }
    int status = 0;
    {
      BackgroundProcess batch(program("pomeseg-cli"), args);
      std::this_thread::sleep_for(std::chrono::microseconds(delay(rng)));
      status = batch.kill(SIGKILL);
    }
    force = status != -SIGKILL || coin(rng) < 3;
    if (status != -SIGKILL) {
      ASSERT_EQ(status, 0) << "an uninterrupted run failed at attempt " << attempt;
      ++finishedFirst;
      continue;
    }
    ++landed;
    const int items = checkItemsWhole(out, reference, landed, published);
    ASSERT_GE(items, 0);
    itemsSeen += items;
    bool partial = false;
    if (fs::exists(out / "items")) {  // a kill can land before the batch has made its items folder
      for (const auto& entry : fs::directory_iterator(out / "items")) {
        partial = partial || entry.path().filename().string().rfind(".partial-", 0) == 0;
      }
    }
    withPartial += partial ? 1 : 0;
  }
  ASSERT_EQ(landed, kills) << "the batch kept finishing before its kill";
  EXPECT_GT(withPartial, 0) << "no kill landed while an item was being made";

  // The batch's own reader accepts what the kills left, and a run resumes it to the uninterrupted batch.
  const ProcessResult status = runCli({"batch", "status", out.string(), "--json"});
  ASSERT_NE(status.exitCode, -1) << status.err;
  json counts;
  EXPECT_NO_THROW(counts = json::parse(status.out)) << status.out << status.err;
  EXPECT_TRUE(counts.contains("done")) << status.out;
  ASSERT_EQ(runCli({"batch", "run", manifest, "--out", out.string(), "--jobs", "2", "--quiet"}).exitCode, 0);
  EXPECT_EQ(checkItemsWhole(out, reference, landed, published), static_cast<int>(specs.size()));
  for (const auto& entry : fs::directory_iterator(out / "items")) {
    const std::string name = entry.path().filename().string();
    EXPECT_TRUE(name.front() != '.' || name == ".locks") << "left behind: " << entry.path();
  }
  RecordProperty("kills", landed);
  std::printf(
      "[ batch kills ] %d kills in %d runs (%d finished before their kill), %d left a partial item; %d whole "
      "items checked after the kills; an uninterrupted run took %.2f s\n",
      landed, landed + finishedFirst, finishedFirst, withPartial, itemsSeen,
      std::chrono::duration<double>(whole).count());
}

}  // namespace
}  // namespace pomeseg::test
