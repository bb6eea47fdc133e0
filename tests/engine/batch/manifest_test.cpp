// Batch manifests: every input kind, defaults, relative paths, per-item configuration, and bad rows that are reported
// one line each while the other rows are still read.
#include "engine/batch/manifest.h"

#include "engine/core/error.h"
#include "tests/support/test_paths.h"

#include <gtest/gtest.h>

#include <algorithm>

namespace pomeseg::batch {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

/// A folder with one of every input a manifest can name.
class ManifestTest : public ::testing::Test {
 protected:
  void SetUp() override {
    fs::create_directories(dir_ / "sessions" / "s1");
    test::writeFile(dir_ / "sessions" / "s1" / "session.json", "{}");
    test::writeFile(dir_ / "sessions" / "s1" / "scene_gt.json", "{}");
    fs::create_directories(dir_ / "sessions" / "nogt");
    test::writeFile(dir_ / "sessions" / "nogt" / "session.json", "{}");
    fs::create_directories(dir_ / "frames");
    for (const char* name : {"c.png", "d.png", "k.json", "cloud.pcd", "rec.bag", "gt.json"}) {
      test::writeFile(dir_ / "frames" / name, "x");
    }
  }

  Manifest parse(const std::string& text, const std::string& name = "m.csv") {
    test::writeFile(dir_ / name, text);
    return readManifest(dir_ / name);
  }

  /// The problem of the row with `row`, or a failure.
  static std::string problemOf(const Manifest& m, std::size_t row) {
    for (const ManifestProblem& p : m.problems) {
      if (p.row == row) {
        return p.line();
      }
    }
    ADD_FAILURE() << "no problem on row " << row;
    return {};
  }

  test::TempDir dir_;
};

TEST_F(ManifestTest, EveryKindWithDefaultsAndRelativePaths) {
  const Manifest m = parse(
      "id,kind,input,steps,gt,seed,views,config\n"
      "# a comment line, and a blank one\n"
      "\n"
      "s1,,sessions/s1,,,,,\n"
      "n1,session,sessions/nogt,scan;export:coco,,42,,\n"
      "sim,,preset:trellis-demo,,,1001,3,\"segmentation.sweeps=60;segmentation.burn_in=20\"\n"
      "f1,rgbd,frames/c.png;frames/d.png;frames/k.json,scan;evaluate,frames/gt.json,,,\n"
      "c1,,frames/cloud.pcd,scan;export:ply,,,,\n"
      "b1,,frames/rec.bag,,,,,\n");
  ASSERT_TRUE(m.problems.empty()) << m.problems.front().line();
  ASSERT_EQ(m.items.size(), 6U);
  EXPECT_EQ(m.rows, 6U);

  const BatchItem& s1 = m.items[0];
  EXPECT_EQ(s1.kind, InputKind::Session);
  EXPECT_EQ(s1.row, 4U);
  EXPECT_EQ(s1.index, 0U);
  EXPECT_EQ(s1.inputs.front(), (dir_.path() / "sessions" / "s1").lexically_normal());
  ASSERT_TRUE(s1.groundTruth.has_value());  // the session's own scene_gt.json
  EXPECT_EQ(s1.groundTruth->filename(), "scene_gt.json");
  ASSERT_EQ(s1.steps.size(), 2U);  // default: scan, and evaluate because there is ground truth
  EXPECT_EQ(s1.steps[1].name(), "evaluate");
  EXPECT_EQ(s1.seed, 1U);

  const BatchItem& n1 = m.items[1];
  EXPECT_FALSE(n1.groundTruth.has_value());
  EXPECT_EQ(n1.seed, 42U);
  ASSERT_EQ(n1.steps.size(), 2U);
  EXPECT_EQ(n1.steps[1].name(), "export:coco");

  const BatchItem& sim = m.items[2];
  EXPECT_EQ(sim.kind, InputKind::Simulated);
  EXPECT_EQ(sim.preset, "trellis-demo");
  EXPECT_EQ(sim.views, 3);
  EXPECT_EQ(sim.configOverrides, json({{"segmentation", {{"sweeps", 60}, {"burn_in", 20}}}}));
  EXPECT_EQ(sim.steps.size(), 2U);  // a simulated scan has its truth: evaluate by default

  EXPECT_EQ(m.items[3].kind, InputKind::RgbdFrame);
  EXPECT_EQ(m.items[3].inputs.size(), 3U);
  EXPECT_EQ(m.items[4].kind, InputKind::Cloud);
  EXPECT_EQ(m.items[5].kind, InputKind::Bag);
  EXPECT_EQ(m.items[5].steps.size(), 1U);  // no truth: scan only
}

TEST_F(ManifestTest, BadRowsAreReportedOneLineEachAndTheOthersStillRead) {
  const Manifest m = parse(
      "id,input,steps,seed,views\n"
      "ok1,sessions/s1,scan,,\n"
      "missing,sessions/none,scan,,\n"
      "ok1,sessions/s1,scan,,\n"
      "typo,sessions/s1,scan;segmnt,,\n"
      "short,sessions/s1\n"
      "badseed,sessions/s1,scan,-3,\n"
      "nanseed,sessions/s1,scan,NaN,\n"
      "views,sessions/s1,scan,,4\n"
      "noevalgt,sessions/nogt,scan;evaluate,,\n"
      "coco,frames/cloud.pcd,scan;export:coco,,\n"
      "firstnotscan,sessions/s1,evaluate;scan,,\n"
      "bad id!,sessions/s1,scan,,\n"
      "nofolder,frames/c.png,scan,,\n"
      "ok2,preset:single-apple,scan,7,2\n");
  ASSERT_EQ(m.items.size(), 2U);
  EXPECT_EQ(m.items[0].id, "ok1");
  EXPECT_EQ(m.items[1].id, "ok2");
  EXPECT_EQ(m.items[1].index, 13U);  // its row index counts the bad rows: shards stay stable when rows are fixed
  EXPECT_EQ(m.problems.size(), 12U);
  EXPECT_NE(problemOf(m, 3).find("m.csv:3 (item missing): input"), std::string::npos);
  EXPECT_NE(problemOf(m, 3).find("no such file"), std::string::npos);
  EXPECT_NE(problemOf(m, 4).find("duplicate id 'ok1' (first on row 2)"), std::string::npos);
  EXPECT_NE(problemOf(m, 5).find("unknown step 'segmnt'"), std::string::npos);
  EXPECT_NE(problemOf(m, 6).find("(item short): has 2 fields, the header 5"), std::string::npos);
  EXPECT_NE(problemOf(m, 7).find("seed '-3'"), std::string::npos);
  EXPECT_NE(problemOf(m, 8).find("seed 'NaN'"), std::string::npos);
  EXPECT_NE(problemOf(m, 9).find("views applies to simulated items only"), std::string::npos);
  EXPECT_NE(problemOf(m, 10).find("evaluate needs ground truth"), std::string::npos);
  EXPECT_NE(problemOf(m, 11).find("export:coco needs the views of a session"), std::string::npos);
  EXPECT_NE(problemOf(m, 12).find("the first step must be scan"), std::string::npos);
  EXPECT_NE(problemOf(m, 13).find("id 'bad id!'"), std::string::npos);
  EXPECT_NE(problemOf(m, 14).find("is not a session folder"), std::string::npos);
  for (const ManifestProblem& p : m.problems) {
    EXPECT_EQ(p.line().find('\n'), std::string::npos) << p.line();
  }
}

TEST_F(ManifestTest, QuotedFieldsAndAnUnclosedQuote) {
  const Manifest m = parse(
      "id,input,config\n"
      "q1,\"sessions/s1\",\"segmentation.concentration=0.5\"\n"
      "q2,sessions/s1,\"pipeline = \"\"broken\n");
  ASSERT_EQ(m.items.size(), 1U);
  EXPECT_EQ(m.items[0].configOverrides, json({{"segmentation", {{"concentration", 0.5}}}}));
  ASSERT_EQ(m.problems.size(), 1U);
  EXPECT_NE(m.problems[0].line().find("a quoted field is not closed"), std::string::npos);
}

TEST_F(ManifestTest, AProblemIsOneLineWhateverTheRowHolds) {
  // Found by the manifest fuzzer: a quoted field may hold line breaks and control bytes.
  const Manifest m = parse("id,input,steps\n\"two\nlines\",sessions/s1,scan\nok,sessions/s1,\"scan;a\tb\x01\"\n");
  ASSERT_EQ(m.problems.size(), 2U);
  const std::string first = m.problems[0].line();
  const std::string second = m.problems[1].line();
  EXPECT_EQ(first.find('\n'), std::string::npos) << first;
  EXPECT_NE(first.find("two\\nlines"), std::string::npos) << first;
  EXPECT_NE(second.find("a\\tb\\x01"), std::string::npos) << second;
  EXPECT_EQ(m.problems[1].row, 4U);  // rows count the lines inside the quoted field

  // Also found by it: a JSON manifest whose fields have the wrong types is refused, not a crash.
  EXPECT_THROW((void)parse(R"({"format": 2222, "items": []})", "typed.json"), core::InputError);
  const Manifest typed = parse(R"([{"id": 7.5, "input": "sessions/s1"}, {"id": "x", "input": ["a"]}])", "typed2.json");
  EXPECT_EQ(typed.problems.size(), 2U);
}

TEST_F(ManifestTest, JsonManifestsInBothForms) {
  const Manifest object = parse(R"({"format": "pomeseg-batch-manifest", "version": 1, "items": [
      {"id": "s1", "input": "sessions/s1", "steps": ["scan", "export:masks"], "seed": 5,
       "config": {"segmentation": {"chains": 3}}},
      {"id": "f1", "input": {"color": "frames/c.png", "depth": "frames/d.png", "intrinsics": "frames/k.json",
                             "pose": "0 0 1 0 0 0 1"}},
      {"id": "x", "input": "sessions/s1", "colour": "red"},
      42
  ]})",
                                "m.json");
  ASSERT_EQ(object.items.size(), 2U);
  EXPECT_EQ(object.items[0].steps[1].format, "masks");
  EXPECT_EQ(object.items[0].seed, 5U);
  EXPECT_EQ(object.items[0].configOverrides, json({{"segmentation", {{"chains", 3}}}}));
  EXPECT_EQ(object.items[1].kind, InputKind::RgbdFrame);
  EXPECT_EQ(object.items[1].rgbdPose, "0 0 1 0 0 0 1");
  ASSERT_EQ(object.problems.size(), 2U);
  EXPECT_NE(object.problems[0].line().find("m.json:3 (item x): unknown field 'colour'"), std::string::npos);
  EXPECT_NE(object.problems[1].line().find("m.json:4: an item must be a JSON object"), std::string::npos);

  const Manifest array = parse(R"([{"id": "a", "input": "preset:single-apple", "views": 2}])", "array.json");
  ASSERT_EQ(array.items.size(), 1U);
  EXPECT_EQ(array.items[0].views, 2);
}

TEST_F(ManifestTest, UnusableFilesThrowOneLine) {
  const auto throwsWith = [&](const std::string& text, const std::string& name, const std::string& expected) {
    try {
      (void)parse(text, name);
      ADD_FAILURE() << "no error for " << name;
    } catch (const core::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
  };
  throwsWith("", "empty.csv", "empty manifest");
  throwsWith("# only a comment\n", "comment.csv", "empty manifest");
  throwsWith("id,input,colour\n", "column.csv", "unknown column 'colour'");
  throwsWith("input,steps\n", "noid.csv", "needs at least the columns id and input");
  throwsWith(R"({"items": [)", "truncated.json", "not valid JSON");
  throwsWith(R"({"something": "else"})", "other.json", "not a batch manifest");
  EXPECT_THROW((void)readManifest(dir_ / "absent.csv"), core::InputError);

  const fs::path huge = dir_ / "huge.csv";
  test::writeFile(huge, "id,input\n");
  fs::resize_file(huge, 200U << 20U);  // sparse: costs nothing, refused before it is read
  try {
    (void)readManifest(huge);
    ADD_FAILURE() << "a 200 MiB manifest was read";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("larger than"), std::string::npos) << e.what();
  }
}

TEST(ConfigCell, DottedKeysBecomeAMergePatch) {
  EXPECT_EQ(parseConfigCell(""), json::object());
  EXPECT_EQ(parseConfigCell("a.b=1; a.c=true ;d=text;e=[1,2]"),
            json({{"a", {{"b", 1}, {"c", true}}}, {"d", "text"}, {"e", {1, 2}}}));
  EXPECT_THROW((void)parseConfigCell("=1"), core::InputError);
  EXPECT_THROW((void)parseConfigCell("novalue"), core::InputError);
  EXPECT_THROW((void)parseConfigCell("a=1;a.b=2"), core::InputError);
  EXPECT_THROW((void)parseConfigCell("a..b=2"), core::InputError);
}

}  // namespace
}  // namespace pomeseg::batch
