// Batch folders without the real pipeline: checksums, provenance records, locks, atomic publication, item states,
// Slurm scripts, and the runner driving a stand-in program (skips, failures that do not stop the others, stops).
#include "engine/batch/batch_folder.h"

#include "engine/batch/batch_runner.h"
#include "engine/batch/child_process.h"
#include "engine/batch/file_digest.h"
#include "engine/batch/item_plan.h"
#include "engine/batch/slurm_jobs.h"
#include "engine/core/build_info.h"
#include "engine/core/error.h"
#include "tests/support/test_paths.h"

#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <thread>

namespace pomeseg::batch {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string readAll(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(FileDigest, KnownValueAndFolderSensitivity) {
  EXPECT_EQ(sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  const test::TempDir dir;
  fs::create_directories(dir / "s" / "depth");
  test::writeFile(dir / "s" / "session.json", "{}");
  test::writeFile(dir / "s" / "depth" / "0.png", "pixels");
  const InputDigest first = digestPath(dir / "s");
  EXPECT_EQ(first.files, 2U);
  EXPECT_EQ(first.bytes, 8U);
  EXPECT_EQ(digestPath(dir / "s").sha256, first.sha256);
  test::writeFile(dir / "s" / "depth" / "0.png", "pixelz");
  const std::string changed = digestPath(dir / "s").sha256;
  EXPECT_NE(changed, first.sha256);
  fs::rename(dir / "s" / "depth" / "0.png", dir / "s" / "depth" / "1.png");
  EXPECT_NE(digestPath(dir / "s").sha256, changed);  // same bytes under another name
  EXPECT_EQ(digestPath(dir / "s" / "session.json").sha256, sha256Hex("{}"));
  EXPECT_THROW((void)digestPath(dir / "absent"), core::InputError);
}

TEST(Provenance, RoundTripAndBadRecords) {
  Provenance p;
  p.id = "a";
  p.succeeded = false;
  p.exitStatus = 3;
  p.failedStep = "scan";
  p.error = "bad session";
  p.version = "0.1.0";
  p.commit = "abc";
  p.configSha256 = "c";
  p.settingsSha256 = "s";
  p.inputs = {{"/x", "d", 10, 2}};
  p.commands = {{"scan", "--out", "run"}};
  p.seconds = 2.0;
  p.stepSeconds = 1.5;
  p.stepTimes = {{"scan", 1.5}};
  const json document = provenanceToJson(p);
  EXPECT_EQ(document["status"], "failed");
  EXPECT_DOUBLE_EQ(document["overhead_seconds"].get<double>(), 0.5);
  const Provenance back = provenanceFromJson(document, "t");
  EXPECT_EQ(provenanceToJson(back), document);

  EXPECT_THROW((void)provenanceFromJson(json::array(), "t"), core::InputError);
  json newer = document;
  newer["version"] = 99;
  EXPECT_THROW((void)provenanceFromJson(newer, "t"), core::InputError);
  json broken = document;
  broken.erase("inputs");
  EXPECT_THROW((void)provenanceFromJson(broken, "t"), core::InputError);

  const test::TempDir dir;
  EXPECT_FALSE(readProvenance(dir.path()).has_value());
  test::writeFile(dir / "provenance.json", R"({"format": "pomeseg-batch-item", "id": )");  // truncated
  EXPECT_THROW((void)readProvenance(dir.path()), core::InputError);
}

BatchItem sessionItem(const fs::path& session) {
  BatchItem item;
  item.id = "s";
  item.kind = InputKind::Session;
  item.inputs = {session};
  item.steps = {{BatchStep::Kind::Scan, {}}, {BatchStep::Kind::Export, "coco"}};
  return item;
}

TEST(ItemPlan, EffectiveConfigurationAndCommands) {
  const test::TempDir dir;
  BatchItem item = sessionItem(dir / "session");
  const ItemPlan plan = planItem(item, json::object());
  ASSERT_TRUE(plan.config.contains("segmentation"));  // the full document, defaults included
  ASSERT_EQ(plan.commands.size(), 2U);
  EXPECT_EQ(plan.commands[0].args[0], "scan");
  EXPECT_EQ(plan.commands[1].args[0], "export");
  EXPECT_EQ(plan.commands[1].args.back(), (dir / "session").string());  // the 2D export names its session

  // The same settings written another way hash the same; another value does not.
  const ItemPlan explicitDefaults = planItem(item, plan.config);
  EXPECT_EQ(explicitDefaults.configSha256, plan.configSha256);
  EXPECT_EQ(explicitDefaults.settingsSha256, plan.settingsSha256);
  item.configOverrides = {{"segmentation", {{"chains", 3}}}};
  const ItemPlan three = planItem(item, json::object());
  EXPECT_NE(three.configSha256, plan.configSha256);
  EXPECT_EQ(three.config["segmentation"]["chains"], 3);
  item.seed = 9;
  EXPECT_NE(planItem(item, json::object()).settingsSha256, three.settingsSha256);

  item.configOverrides = {{"segmentation", {{"chains", -1}}}};
  EXPECT_THROW((void)planItem(item, json::object()), core::InputError);
  item.configOverrides = {{"no_such_section", 1}};
  EXPECT_THROW((void)planItem(item, json::object()), core::InputError);
}

TEST(BatchFolder, LocksPublicationAndLeftovers) {
  const test::TempDir dir;
  {
    std::optional<ItemLock> first = ItemLock::tryAcquire(dir.path(), "a");
    ASSERT_TRUE(first.has_value());
    EXPECT_FALSE(ItemLock::tryAcquire(dir.path(), "a").has_value());
    EXPECT_TRUE(ItemLock::tryAcquire(dir.path(), "b").has_value());
  }
  EXPECT_TRUE(ItemLock::tryAcquire(dir.path(), "a").has_value());  // released with its owner

  fs::create_directories(partialFolder(dir.path(), "a"));
  test::writeFile(partialFolder(dir.path(), "a") / "v", "1");
  publishItem(dir.path(), "a");
  EXPECT_EQ(readAll(itemFolder(dir.path(), "a") / "v"), "1");
  fs::create_directories(partialFolder(dir.path(), "a"));
  test::writeFile(partialFolder(dir.path(), "a") / "w", "2");
  publishItem(dir.path(), "a");  // replaces the whole folder
  EXPECT_FALSE(fs::exists(itemFolder(dir.path(), "a") / "v"));
  EXPECT_EQ(readAll(itemFolder(dir.path(), "a") / "w"), "2");
  EXPECT_FALSE(fs::exists(partialFolder(dir.path(), "a")));

  fs::create_directories(partialFolder(dir.path(), "b"));
  removeLeftovers(dir.path(), "b");
  EXPECT_FALSE(fs::exists(partialFolder(dir.path(), "b")));

  EXPECT_THROW((void)readBatchRecord(dir.path()), core::InputError);
  writeBatchRecord(dir.path(), {"/m.csv", {{"segmentation", {{"chains", 1}}}}, ""});
  EXPECT_EQ(readBatchRecord(dir.path()).baseConfig["segmentation"]["chains"], 1);
}

TEST(SlurmJobs, ArraySpecsAndTheScript) {
  EXPECT_EQ(arraySpec({0, 1, 2, 3, 4, 5}, 2), "0-5%2");
  EXPECT_EQ(arraySpec({4, 1, 3, 3}, 0), "1,3-4");
  EXPECT_EQ(arraySpec({7}, 1), "7%1");
  SlurmOptions options;
  options.program = "/opt/pomeseg/bin/pomeseg-cli";
  options.manifest = "/data/season's rows.csv";
  options.out = "/scratch/batch";
  options.shards = 6;
  options.tasks = {1, 5};
  options.arrayLimit = 2;
  options.time = "00:30:00";
  options.mem = "4G";
  options.partition = "short";
  const std::string script = sbatchScript(options);
  EXPECT_NE(script.find("#SBATCH --array=1,5%2\n"), std::string::npos) << script;
  EXPECT_NE(script.find("#SBATCH --output=/scratch/batch/slurm/logs/%A_%a.out\n"), std::string::npos);
  EXPECT_NE(script.find("#SBATCH --time=00:30:00\n"), std::string::npos);
  EXPECT_NE(script.find("#SBATCH --mem=4G\n"), std::string::npos);
  EXPECT_NE(script.find("#SBATCH --partition=short\n"), std::string::npos);
  EXPECT_NE(script.find("'/data/season'\\''s rows.csv'"), std::string::npos) << script;  // quoted for the shell
  EXPECT_NE(script.find("--shard \"${SLURM_ARRAY_TASK_ID}/6\""), std::string::npos);
  EXPECT_EQ(script.find("--config"), std::string::npos);
}

/// A stand-in for pomeseg-cli: writes run/apples.json; fails when the seed is 13; sleeps when it is 99.
class FakeProgram {
 public:
  FakeProgram() {
    test::writeFile(path(),
                    "#!/bin/sh\n"
                    "seed=''; out=''; prev=''\n"
                    "for a in \"$@\"; do\n"
                    "  [ \"$prev\" = --seed ] && seed=$a\n"
                    "  [ \"$prev\" = --out ] && out=$a\n"
                    "  prev=$a\n"
                    "done\n"
                    "echo \"$@\" >> \"" +
                        (dir_ / "calls").string() +
                        "\"\n"
                        "if [ \"$seed\" = 13 ]; then echo 'pomeseg-cli: session: unlucky seed' >&2; exit 1; fi\n"
                        "if [ \"$seed\" = 99 ]; then sleep 30; fi\n"
                        "mkdir -p \"$out\" && echo '{\"apples\": []}' > \"$out/apples.json\"\n");
    fs::permissions(path(), fs::perms::owner_all);
  }
  [[nodiscard]] fs::path path() const { return dir_ / "fake-cli"; }
  [[nodiscard]] std::size_t calls() const {
    std::ifstream in(dir_ / "calls");
    std::size_t n = 0;
    for (std::string line; std::getline(in, line);) {
      ++n;
    }
    return n;
  }

 private:
  test::TempDir dir_;
};

class RunnerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    fs::create_directories(dir_ / "s1");
    test::writeFile(dir_ / "s1" / "session.json", "{}");
  }
  Manifest manifest(const std::string& rows) {
    test::writeFile(dir_ / "m.csv", "id,input,steps,seed\n" + rows);
    return readManifest(dir_ / "m.csv");
  }
  RunOptions options(int jobs = 2) const {
    RunOptions o;
    o.program = fake_.path();
    o.out = dir_ / "out";
    o.jobs = jobs;
    return o;
  }
  test::TempDir dir_;
  FakeProgram fake_;
};

TEST_F(RunnerTest, FailuresDoNotStopTheOthersAndDoneItemsAreSkipped) {
  const Manifest m = manifest("a,s1,scan,1\nb,s1,scan,13\nc,s1,scan,2\nd,nowhere,scan,3\n");
  const BatchResult first = runBatch(m, options(), {}, {});
  ASSERT_EQ(first.outcomes.size(), 4U);
  EXPECT_EQ(first.count(ItemOutcome::Kind::Done), 2U);
  EXPECT_EQ(first.count(ItemOutcome::Kind::Failed), 1U);
  EXPECT_EQ(first.count(ItemOutcome::Kind::Invalid), 1U);
  EXPECT_EQ(first.failures(), 2U);
  EXPECT_EQ(first.outcomes[1].message, "scan: session: unlucky seed");
  const fs::path out = dir_ / "out";
  EXPECT_TRUE(fs::exists(itemFolder(out, "a") / "run" / "apples.json"));
  EXPECT_TRUE(fs::exists(itemFolder(out, "a") / "config.json"));
  const auto failed = readProvenance(itemFolder(out, "b"));
  ASSERT_TRUE(failed.has_value());
  EXPECT_FALSE(failed->succeeded);
  EXPECT_EQ(failed->exitStatus, 1);
  EXPECT_EQ(failed->error, "session: unlucky seed");
  const auto done = readProvenance(itemFolder(out, "a"));
  ASSERT_TRUE(done.has_value());
  EXPECT_EQ(done->commit, core::buildCommit());
  EXPECT_EQ(done->inputs.size(), 1U);
  EXPECT_GE(done->seconds, done->stepSeconds);
  EXPECT_EQ(fake_.calls(), 3U);

  const BatchResult second = runBatch(m, options(), {}, {});
  EXPECT_EQ(second.count(ItemOutcome::Kind::Skipped), 2U);
  EXPECT_EQ(second.count(ItemOutcome::Kind::Failed), 1U);  // a failed item is tried again
  EXPECT_EQ(fake_.calls(), 4U);

  const auto states = assessBatch(out, m, json::object());
  ASSERT_EQ(states.size(), 4U);
  EXPECT_EQ(states[0].status, ItemStatus::Done);
  EXPECT_EQ(states[1].status, ItemStatus::Failed);
  EXPECT_EQ(states[3].status, ItemStatus::Invalid);

  // A changed input or configuration makes a done item stale, and the next run re-does only it.
  test::writeFile(dir_ / "s1" / "extra.txt", "new");
  EXPECT_EQ(assessBatch(out, m, json::object())[0].status, ItemStatus::Stale);
  EXPECT_NE(assessBatch(out, m, json::object())[0].message.find("changed"), std::string::npos);
  EXPECT_EQ(assessBatch(out, m, json::object(), false)[0].status, ItemStatus::Done);  // --quick
  const json otherConfig = {{"segmentation", {{"chains", 3}}}};
  EXPECT_EQ(assessBatch(out, m, otherConfig, false)[0].message, "the configuration changed");
  const BatchResult third = runBatch(m, options(), {}, {});
  EXPECT_EQ(third.count(ItemOutcome::Kind::Done), 2U);  // a and c again, their input changed
  EXPECT_NE(third.outcomes[0].message.find("re-run: input"), std::string::npos);
}

TEST_F(RunnerTest, ShardsTakeEveryNthRow) {
  const Manifest m = manifest("a,s1,scan,1\nb,s1,scan,2\nc,s1,scan,3\nd,s1,scan,4\ne,s1,scan,5\n");
  RunOptions o = options(1);
  o.shardIndex = 1;
  o.shardCount = 2;
  const BatchResult result = runBatch(m, o, {}, {});
  ASSERT_EQ(result.outcomes.size(), 2U);
  EXPECT_EQ(result.outcomes[0].id, "b");
  EXPECT_EQ(result.outcomes[1].id, "d");
  EXPECT_FALSE(fs::exists(itemFolder(o.out, "a")));
  EXPECT_EQ(readProvenance(itemFolder(o.out, "b"))->shard, "1/2");
  EXPECT_EQ(parseShard("3/10"), std::make_pair(std::size_t{3}, std::size_t{10}));
  for (const char* bad : {"10/10", "1", "a/b", "1/0", "-1/3", "1/2/3", ""}) {
    EXPECT_THROW((void)parseShard(bad), core::InputError) << bad;
  }
}

TEST_F(RunnerTest, AStopKillsTheStepAndLeavesNoHalfItem) {
  const Manifest m = manifest("slow,s1,scan,99\nlater,s1,scan,1\n");
  std::stop_source stop;
  std::jthread stopper([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    stop.request_stop();
  });
  const auto start = std::chrono::steady_clock::now();
  const BatchResult result = runBatch(m, options(1), {}, stop.get_token());
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(10));  // not the step's 30 s
  EXPECT_EQ(result.outcomes[0].kind, ItemOutcome::Kind::Cancelled);
  EXPECT_EQ(result.outcomes[1].kind, ItemOutcome::Kind::Cancelled);
  EXPECT_FALSE(fs::exists(itemFolder(dir_ / "out", "slow")));
  EXPECT_FALSE(fs::exists(partialFolder(dir_ / "out", "slow")));
  EXPECT_EQ(assessBatch(dir_ / "out", m, json::object())[0].status, ItemStatus::Pending);
}

TEST(ChildProcess, ExitStatusSignalsAndAMissingProgram) {
  const test::TempDir dir;
  const fs::path log = dir / "log";
  const ChildExit ok = runChild("/bin/sh", {"-c", "echo out; echo err >&2; exit 3"}, dir.path(), log, log, {});
  EXPECT_EQ(ok.status, 3);
  EXPECT_EQ(readAll(log), "out\nerr\n");
  const ChildExit killed = runChild("/bin/sh", {"-c", "kill -SEGV $$"}, dir.path(), log, log, {});
  EXPECT_EQ(killed.signal, SIGSEGV);
  EXPECT_EQ(killed.status, 128 + SIGSEGV);
  EXPECT_THROW((void)runChild(dir / "no-such-program", {}, dir.path(), log, log, {}), std::system_error);
  EXPECT_THROW((void)runChild("/bin/true", {}, dir / "no-such-folder", log, log, {}), std::system_error);
  EXPECT_FALSE(currentExecutable().empty());
}

}  // namespace
}  // namespace pomeseg::batch
