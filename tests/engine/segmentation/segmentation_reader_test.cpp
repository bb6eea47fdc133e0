// A run's apples.json and segmentation.json read back as written, and refused with the file named when broken.
#include "engine/segmentation/segmentation_reader.h"

#include "engine/core/error.h"
#include "engine/io/json_file.h"
#include "engine/segmentation/segmentation.h"
#include "tests/support/test_paths.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace pomeseg::segmentation {
namespace {

SegmentationResult threeParts() {
  SegmentationResult r;
  r.method = "dp-gpis";
  r.observations.resize(3);
  r.posterior.entropy = {0.1, 0.9, 0.0};
  r.posterior.object = {0, 0, -1};
  r.posterior.cluster = {0, 0, -1};
  r.posterior.backgroundProbability = {0.05, 0.3, 0.99};
  r.posterior.associationProbability = {0.95, 0.6, 0.99};
  r.run.logJointTrace = {{-10.0, -8.0, -7.5}, {-11.0, -7.9, -7.6}};
  r.run.componentTrace = {{1, 1, 1}, {2, 1, 1}};
  r.run.sweepsDone = 3;
  r.config.sampler.burnIn = 2;
  AppleEstimate apple;
  apple.id = 4;
  apple.centre = {0.8, 0.1, 0.3};
  apple.centreStd = {0.001, 0.002, 0.003};
  apple.radius = 0.036;
  apple.radiusLow = 0.033;
  apple.radiusHigh = 0.039;
  apple.radiusQ25 = 0.035;
  apple.radiusQ75 = 0.037;
  apple.centreLow = apple.centre.array() - 0.002;
  apple.centreHigh = apple.centre.array() + 0.002;
  apple.centreQ25 = apple.centre.array() - 0.001;
  apple.centreQ75 = apple.centre.array() + 0.001;
  apple.parts = 2;
  apple.probability = 0.8;
  apple.partIds = {0, 1};
  apple.intervals = IntervalKind::AssignmentsOnly;
  r.apples = {apple};
  return r;
}

TEST(SegmentationReader, ReadsBackWhatWasWritten) {
  const test::TempDir dir;
  writeSegmentation(dir.path(), threeParts(),
                    {{"parts", nlohmann::json::array(
                                   {nlohmann::json::object(), nlohmann::json::object(), nlohmann::json::object()})}});
  const SegmentationResult back = readSegmentation(dir.path());
  EXPECT_EQ(back.method, "dp-gpis");
  ASSERT_EQ(back.posterior.entropy.size(), 3U);
  EXPECT_DOUBLE_EQ(back.posterior.entropy[1], 0.9);
  EXPECT_EQ(back.posterior.object, (std::vector<std::int32_t>{0, 0, -1}));
  ASSERT_EQ(back.apples.size(), 1U);
  const AppleEstimate& a = back.apples[0];
  EXPECT_EQ(a.id, 4);
  EXPECT_EQ(a.partIds, (std::vector<std::uint32_t>{0, 1}));
  EXPECT_DOUBLE_EQ(a.radiusLow, 0.033);
  EXPECT_DOUBLE_EQ(a.radiusQ75, 0.037);
  EXPECT_NEAR(a.centreHigh.z(), 0.302, 1e-12);
  EXPECT_DOUBLE_EQ(a.probability, 0.8);
  EXPECT_EQ(a.intervals, IntervalKind::AssignmentsOnly);
  ASSERT_EQ(back.run.logJointTrace.size(), 2U);
  EXPECT_EQ(back.run.componentTrace[1], (std::vector<int>{2, 1, 1}));
  EXPECT_EQ(back.config.sampler.burnIn, 2);
}

TEST(SegmentationReader, BrokenFilesAreNamed) {
  const test::TempDir dir;
  EXPECT_THROW((void)readSegmentation(dir.path()), core::InputError);  // nothing there
  writeSegmentation(dir.path(), threeParts(),
                    {{"parts", nlohmann::json::array(
                                   {nlohmann::json::object(), nlohmann::json::object(), nlohmann::json::object()})}});
  const auto expectError = [&](const std::string& file, const std::string& text, const std::string& part) {
    const std::string original = io::readTextFile(dir / file);
    test::writeFile(dir / file, text);
    try {
      (void)readSegmentation(dir.path());
      ADD_FAILURE() << "accepted " << text;
    } catch (const core::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(file), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
    test::writeFile(dir / file, original);
  };
  expectError("apples.json", R"({"format": "pomeseg-apples", "apples": [{"id": 1)", "not valid JSON");
  expectError("apples.json", R"({"format": "something else", "apples": []})", "not a pomeseg apples file");
  expectError("apples.json", R"({"format": "pomeseg-apples", "apples": [{"id": 1, "center": [1, 2]}]})", "malformed");
  expectError("apples.json",
              R"({"format": "pomeseg-apples", "apples": [{"id": 1, "center": [1, 2, 3], "radius": 0.04,
                  "intervals": "exact"}]})",
              "intervals must be");
  expectError("segmentation.json", R"({"objects": []})", "no parts");
  expectError("segmentation.json", R"({"parts": [{}], "objects": [{"id": 4, "parts": [0, 7]}]})", "names part 7");
  EXPECT_NO_THROW((void)readSegmentation(dir.path()));  // restored
}

}  // namespace
}  // namespace pomeseg::segmentation
