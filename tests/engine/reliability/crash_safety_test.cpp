// The kill harness: a writer process saving one kind of user file over and over is SIGKILLed at random moments, 200
// times per kind; after every kill the file must be one whole version (the old or the new), accepted by pomeseg's
// reader. And a save that hits the file-size limit (as on a full disk) fails with one clear message, the previous
// version intact.
#include "engine/core/error.h"
#include "tests/engine/reliability/versioned_writes.h"
#include "tests/support/background_process.h"
#include "tests/support/run_process.h"
#include "tests/support/test_paths.h"
#include "tests/support/without_file_permission_override.h"

#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <random>
#include <thread>

namespace pomeseg::test {
namespace {

constexpr int kKills = 200;

/// Temporaries a killed write left (hidden ".NAME.tmp-HOST-PID-N" files: nothing reads them; the next process's
/// first save into the folder removes them), of any writer or of process `pid`.
int temporariesIn(const std::filesystem::path& folder, int pid = 0) {
  const std::string mark = "-" + std::to_string(pid) + "-";
  int n = 0;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    const std::string name = entry.path().filename().string();
    const auto at = name.find(".tmp-");
    n += at != std::string::npos && (pid == 0 || name.find(mark, at) != std::string::npos) ? 1 : 0;
  }
  return n;
}

class CrashSafety : public ::testing::TestWithParam<std::string> {};

TEST_P(CrashSafety, EveryKillLeavesOneWholeVersionThatTheReaderAccepts) {
  const std::string kind = GetParam();
  const TempDir dir;
  // Version 1 on disk, and how long one save takes (the kills spread over three saves).
  const auto start = std::chrono::steady_clock::now();
  writeVersion(kind, dir.path(), 1);
  const auto saveTime = std::chrono::steady_clock::now() - start;
  ASSERT_EQ(readVersion(kind, dir.path()), 1);
  const auto spread = std::chrono::duration_cast<std::chrono::microseconds>(saveTime * 3).count() + 1000;
  std::mt19937 rng(7);
  std::uniform_int_distribution<long> delay(0, spread);
  int killedMidWrite = 0;
  int seenVersion2 = 0;
  for (int k = 0; k < kKills; ++k) {
    BackgroundProcess writer(CRASH_WRITER_PATH, {kind, dir.path().string()});
    ASSERT_EQ(writer.readLine(std::chrono::seconds(30)), "ready") << "kill " << k;
    const int writerPid = writer.pid();
    std::this_thread::sleep_for(std::chrono::microseconds(delay(rng)));
    ASSERT_EQ(writer.kill(SIGKILL), -SIGKILL) << "the writer ended by itself at kill " << k;
    int version = 0;
    try {
      version = readVersion(kind, dir.path());
    } catch (const std::exception& e) {
      FAIL() << "after kill " << k << ": " << e.what();
    }
    EXPECT_TRUE(version == 1 || version == 2) << version;
    seenVersion2 += version == 2 ? 1 : 0;
    killedMidWrite += temporariesIn(dir.path(), writerPid) > 0 ? 1 : 0;  // its own temporary: killed mid-write
  }
  // Some kills landed while the file was being written (a killed save leaves its temporary; a PCD save compresses
  // before it opens the file, so most of its kills land before), and saves also completed between kills.
  EXPECT_GT(killedMidWrite, 0);
  EXPECT_GT(seenVersion2, 0);
  RecordProperty("kills", kKills);
  RecordProperty("kills_mid_write", killedMidWrite);
  std::printf("[ %s ] %d kills, %d mid-write, version 2 on disk after %d\n", kind.c_str(), kKills, killedMidWrite,
              seenVersion2);
  // A later process's first save into the folder removes the temporaries the killed writers left (a save that
  // completes, in a process of its own: crash_writer under a file-size limit no save reaches).
  const int leftByKills = temporariesIn(dir.path());
  const ProcessResult once = runProcess(CRASH_WRITER_PATH, {kind, dir.path().string(), "--fsize-limit", "1073741824"});
  ASSERT_EQ(once.exitCode, 0) << once.out << once.err;
  EXPECT_EQ(temporariesIn(dir.path()), 0) << "of the " << leftByKills << " temporaries the killed writers left";
  RecordProperty("temporaries_removed", leftByKills);
  std::printf("[ %s ] %d temporaries of killed writers removed by the next save\n", kind.c_str(), leftByKills);
  // A save after all that still works.
  writeVersion(kind, dir.path(), 2);
  EXPECT_EQ(readVersion(kind, dir.path()), 2);
}

TEST_P(CrashSafety, ASaveOverTheFileSizeLimitFailsClearlyAndKeepsThePreviousVersion) {
  const std::string kind = GetParam();
  const TempDir dir;
  writeVersion(kind, dir.path(), 1);
  const ProcessResult r = runProcess(CRASH_WRITER_PATH, {kind, dir.path().string(), "--fsize-limit", "4096"});
  EXPECT_EQ(r.exitCode, 3) << r.out << r.err;
  const std::string message = r.out.substr(0, r.out.find('\n'));
  EXPECT_FALSE(message.empty());
  EXPECT_EQ(r.out.find('\n'), r.out.size() - 1) << "one line: " << r.out;
  EXPECT_TRUE(message.find("cannot write") != std::string::npos || message.find("too large") != std::string::npos)
      << message;
  EXPECT_EQ(readVersion(kind, dir.path()), 1);
  EXPECT_EQ(temporariesIn(dir.path()), 0) << "a failed save removes its temporary";
}

TEST_P(CrashSafety, AMissingFolderOrAFileInsteadOfAFolderIsOneClearError) {
  const std::string kind = GetParam();
  const TempDir dir;
  const auto expectRefused = [&](const std::filesystem::path& folder, const std::string& why) {
    try {
      writeVersion(kind, folder, 1);
      ADD_FAILURE() << kind << " saved into " << folder << " (" << why << ")";
    } catch (const core::InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(folder.string()), std::string::npos) << "does not name the place: " << what;
      EXPECT_EQ(what.find('\n'), std::string::npos) << "one line: " << what;
    }
  };
  if (kind == "batch-record") {
    writeVersion(kind, dir / "new" / "out", 1);  // a batch makes its output folder
    EXPECT_EQ(readVersion(kind, dir / "new" / "out"), 1);
  } else {
    expectRefused(dir / "missing", "no such folder");
    EXPECT_FALSE(std::filesystem::exists(dir / "missing"));
  }
  writeFile(dir / "a-file", "not a folder");
  expectRefused(dir / "a-file", "a file, not a folder");
  EXPECT_EQ(readFile(dir / "a-file"), "not a folder");
}

TEST_P(CrashSafety, AReadOnlyFolderIsOneClearErrorAndThePreviousVersionStays) {
  const std::string kind = GetParam();
  const TempDir dir;
  const std::filesystem::path folder = dir / (kind == "batch-record" ? "out" : "saved");
  std::filesystem::create_directories(folder);
  writeVersion(kind, folder, 1);
  namespace perms = std::filesystem;
  perms::permissions(folder, perms::perms::owner_write | perms::perms::group_write | perms::perms::others_write,
                     perms::perm_options::remove);
  std::string refusal;
  {
    const WithoutFilePermissionOverride asAnyUser;  // CI runs as root, who writes anyway
    ASSERT_TRUE(asAnyUser.active() || geteuid() != 0) << "cannot lower root's permission override here";
    try {
      writeVersion(kind, folder, 2);
    } catch (const core::InputError& e) {
      refusal = e.what();
    }
  }
  perms::permissions(folder, perms::perms::owner_write, perms::perm_options::add);
  ASSERT_FALSE(refusal.empty()) << kind << " saved into a read-only folder";
  EXPECT_NE(refusal.find(folder.string()), std::string::npos) << "does not name the place: " << refusal;
  EXPECT_NE(refusal.find("permission denied"), std::string::npos) << "does not say why: " << refusal;
  EXPECT_EQ(refusal.find('\n'), std::string::npos) << "one line: " << refusal;
  EXPECT_EQ(readVersion(kind, folder), 1);
  EXPECT_EQ(temporariesIn(folder), 0);
}

INSTANTIATE_TEST_SUITE_P(EachKind, CrashSafety, ::testing::ValuesIn(writeKinds()), [](const auto& param) {
  std::string name = param.param;
  std::erase(name, '-');
  return name;
});

}  // namespace
}  // namespace pomeseg::test
