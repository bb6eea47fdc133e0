// Detection metrics on hand-made cases, AUROC, and the readers' handling of bad files.
#include "engine/eval/detection_metrics.h"

#include "engine/core/error.h"
#include "engine/eval/part_metrics.h"
#include "tests/support/test_paths.h"

#include <gtest/gtest.h>

#include <cmath>

namespace pomeseg::eval {
namespace {

TrueApple truth(int id, double x, double visible = 1.0) {
  return TrueApple{id, Eigen::Vector3d(x, 0, 0.5), 0.04, visible};
}
PredictedApple predicted(int id, double x, double radius = 0.041) {
  return PredictedApple{id, Eigen::Vector3d(x, 0, 0.5), radius, 1.0, std::nullopt};
}

TEST(DetectionMetrics, PerfectDetections) {
  const auto m = evaluateDetections({predicted(0, 0.0), predicted(1, 0.2)}, {truth(10, 0.001), truth(11, 0.2)});
  EXPECT_DOUBLE_EQ(m.precision, 1.0);
  EXPECT_DOUBLE_EQ(m.recall, 1.0);
  EXPECT_DOUBLE_EQ(m.f1, 1.0);
  ASSERT_EQ(m.matches.size(), 2U);
  EXPECT_NEAR(m.medianCentreError, 0.0005, 1e-12);
  EXPECT_NEAR(m.medianRadiusError, 0.001, 1e-12);
}

TEST(DetectionMetrics, DiameterErrorsGiveTheBiasBesideTheMeanAbsoluteError) {
  // Radii 41, 43 and 38 mm against 40: diameters +2, +6 and -4 mm off.
  const auto m = evaluateDetections({predicted(0, 0.0, 0.041), predicted(1, 0.2, 0.043), predicted(2, 0.4, 0.038)},
                                    {truth(10, 0.0), truth(11, 0.2), truth(12, 0.4)});
  ASSERT_EQ(m.matches.size(), 3U);
  EXPECT_NEAR(m.diameterMae, 0.004, 1e-12) << "(2 + 6 + 4) / 3 mm";
  EXPECT_NEAR(m.diameterBias, 0.004 / 3.0, 1e-12) << "(2 + 6 - 4) / 3 mm: sizes come out a little large";
  EXPECT_NEAR(m.bins.back().diameterBias, m.diameterBias, 1e-12) << "all three are fully visible";
  const auto none = evaluateDetections({}, {truth(10, 0.0)});
  EXPECT_TRUE(std::isnan(none.diameterMae) && std::isnan(none.diameterBias)) << "nothing matched: no size error";
}

TEST(DetectionMetrics, FalsePositiveAndMissedApple) {
  // One match, one prediction 3 cm off (beyond half the 4 cm radius), one apple missed.
  const auto m =
      evaluateDetections({predicted(0, 0.0), predicted(1, 0.23)}, {truth(10, 0.0), truth(11, 0.2), truth(12, 0.4)});
  EXPECT_DOUBLE_EQ(m.precision, 0.5);
  EXPECT_DOUBLE_EQ(m.recall, 1.0 / 3.0);
  EXPECT_NEAR(m.f1, 2.0 * 0.5 * (1.0 / 3.0) / (0.5 + 1.0 / 3.0), 1e-12);
}

TEST(DetectionMetrics, MatchingIsOneToOneClosestFirst) {
  // Two predictions on one apple: one matches, the other is a false positive.
  const auto m = evaluateDetections({predicted(0, 0.005), predicted(1, 0.001)}, {truth(10, 0.0)});
  ASSERT_EQ(m.matches.size(), 1U);
  EXPECT_EQ(m.matches[0].predicted, 1);
  EXPECT_DOUBLE_EQ(m.precision, 0.5);
  EXPECT_DOUBLE_EQ(m.recall, 1.0);
}

TEST(DetectionMetrics, RecallCountsOnlyVisibleApplesButHiddenMatchesAreNotFalsePositives) {
  const auto m = evaluateDetections({predicted(0, 0.0), predicted(1, 0.2)},
                                    {truth(10, 0.0), truth(11, 0.2, 0.1), truth(12, 0.4, 0.05)});
  EXPECT_EQ(m.visibleTruths, 1U);
  EXPECT_DOUBLE_EQ(m.recall, 1.0);
  EXPECT_DOUBLE_EQ(m.precision, 1.0);  // the barely visible apple found is still a correct detection
}

TEST(DetectionMetrics, EveryAppleAndEachVisibilityBinAreCounted) {
  // Six apples, one per bin edge case; four found (one 3 mm off), and one false positive.
  const std::vector<TrueApple> apples{truth(1, 0.0, 0.02), truth(2, 0.2, 0.10), truth(3, 0.4, 0.24),
                                      truth(4, 0.6, 0.25), truth(5, 0.8, 0.6),  truth(6, 1.0, 1.0)};
  const auto m = evaluateDetections(
      {predicted(0, 0.2), predicted(1, 0.403, 0.045), predicted(2, 0.8), predicted(3, 1.0), predicted(4, 3.0)}, apples);
  EXPECT_EQ(m.visibleTruths, 3U) << "the >= 25 % figure counts apples 4, 5, 6";
  EXPECT_NEAR(m.recall, 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(m.precision, 4.0 / 5.0, 1e-12);
  EXPECT_NEAR(m.recallAll, 4.0 / 6.0, 1e-12);
  EXPECT_NEAR(m.f1All, 2.0 * 0.8 * (4.0 / 6.0) / (0.8 + 4.0 / 6.0), 1e-12);
  ASSERT_EQ(m.bins.size(), 4U);
  const auto expectBin = [&](std::size_t b, double low, std::size_t truths, std::size_t matched) {
    EXPECT_DOUBLE_EQ(m.bins[b].low, low) << b;
    EXPECT_EQ(m.bins[b].truths, truths) << b;
    EXPECT_EQ(m.bins[b].matched, matched) << b;
  };
  expectBin(0, 0.0, 1, 0);   // 2 %
  expectBin(1, 0.10, 2, 2);  // 10 % (the lower edge belongs to the bin) and 24 %
  expectBin(2, 0.25, 1, 0);  // 25 %
  expectBin(3, 0.50, 2, 2);  // 60 % and fully visible
  EXPECT_DOUBLE_EQ(m.bins[1].recall, 1.0);
  EXPECT_NEAR(m.bins[1].f1, 2.0 * 0.8 / 1.8, 1e-12) << "the overall precision with the bin's recall";
  EXPECT_NEAR(m.bins[1].medianCentreError, 0.0015, 1e-9) << "median of 0 and 3 mm";
  EXPECT_NEAR(m.bins[1].medianRadiusError, 0.003, 1e-9);
  EXPECT_DOUBLE_EQ(m.bins[0].recall, 0.0);
  EXPECT_TRUE(std::isnan(m.bins[0].medianCentreError)) << "no match: no error";
  for (const auto& bin : m.bins) {
    if (bin.truths == 0) {
      EXPECT_TRUE(std::isnan(bin.recall) && std::isnan(bin.f1)) << "an empty bin has no recall, not 0";
    }
  }
}

TEST(DetectionMetrics, EmptyInputs) {
  const auto none = evaluateDetections({}, {});
  EXPECT_DOUBLE_EQ(none.precision, 0.0);
  EXPECT_DOUBLE_EQ(none.recall, 0.0);
  EXPECT_DOUBLE_EQ(none.f1, 0.0);
  const auto missed = evaluateDetections({}, {truth(1, 0.0)});
  EXPECT_DOUBLE_EQ(missed.recall, 0.0);
  EXPECT_EQ(missed.truths, 1U);
}

TEST(Auroc, KnownValuesTiesAndEmptyClasses) {
  EXPECT_DOUBLE_EQ(auroc({0.9, 0.8, 0.1, 0.2}, {true, true, false, false}), 1.0);
  EXPECT_DOUBLE_EQ(auroc({0.1, 0.2, 0.9, 0.8}, {true, true, false, false}), 0.0);
  EXPECT_DOUBLE_EQ(auroc({0.5, 0.5}, {true, false}), 0.5);
  EXPECT_DOUBLE_EQ(auroc({0.9, 0.3, 0.5, 0.1}, {true, true, false, false}), 0.75);
  EXPECT_TRUE(std::isnan(auroc({0.1, 0.2}, {true, true})));
  EXPECT_TRUE(std::isnan(auroc({}, {})));
}

TEST(DetectionMetrics, CredibleIntervalCoverageCountsTheTruthInsideEachInterval) {
  // Two predictions with intervals around radius 41 mm: the first's contain the truth (40 mm) in 90 % but not 50 %,
  // the second's in neither; its centre interval holds x only. The baseline-like third has none.
  const auto shifted = [](PredictedApple p) {
    p.centre += Eigen::Vector3d(0.0, 0.002, 0.002);  // y and z 2 mm off the truth, outside their ±1 mm intervals
    return p;
  };
  const auto withIntervals = [](PredictedApple p, double r90lo, double r90hi, double r50lo, double r50hi,
                                const Eigen::Vector3d& halfWidth) {
    p.intervals = AppleIntervals{r90lo,
                                 r90hi,
                                 r50lo,
                                 r50hi,
                                 p.centre - halfWidth,
                                 p.centre + halfWidth,
                                 p.centre - 0.5 * halfWidth,
                                 p.centre + 0.5 * halfWidth};
    return p;
  };
  const auto m = evaluateDetections(
      {withIntervals(predicted(0, 0.0), 0.038, 0.044, 0.0405, 0.042, Eigen::Vector3d::Constant(0.01)),
       withIntervals(shifted(predicted(1, 0.2 + 0.003)), 0.0405, 0.044, 0.0407, 0.042,
                     Eigen::Vector3d(0.004, 1e-3, 1e-3)),
       predicted(2, 0.4)},
      {truth(10, 0.0), truth(11, 0.2), truth(12, 0.4)});
  ASSERT_EQ(m.matches.size(), 3U);
  EXPECT_EQ(m.intervalMatches, 2U);
  EXPECT_DOUBLE_EQ(m.radiusCoverage90, 0.5);
  EXPECT_DOUBLE_EQ(m.radiusCoverage50, 0.0);
  EXPECT_DOUBLE_EQ(m.centreCoverage90, 4.0 / 6.0) << "3 coordinates of the first, x of the second";
  const auto none = evaluateDetections({predicted(0, 0.0)}, {truth(10, 0.0)});
  EXPECT_EQ(none.intervalMatches, 0U);
  EXPECT_TRUE(std::isnan(none.radiusCoverage90));
}

void expectInputError(const std::filesystem::path& file, const std::string& bytes, const std::string& part,
                      bool truth = false) {
  test::writeFile(file, bytes);
  try {
    if (truth) {
      (void)readTrueApples(file);
    } else {
      (void)readApples(file);
    }
    ADD_FAILURE() << "no error for: " << bytes;
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(file.filename().string()), std::string::npos) << e.what();
  }
}

TEST(PartCalibration, TheExpectedCalibrationErrorOfKnownPairs) {
  // Four parts stated 0.95 sure, three right; two stated 0.35 sure, one right: |0.75 − 0.95| · 4/6 + |0.5 − 0.35| ·
  // 2/6.
  PartAssociationMetrics m;
  reliabilityOf({0.95, 0.95, 0.95, 0.95, 0.35, 0.35}, {true, true, true, false, true, false}, m);
  ASSERT_EQ(m.reliability.size(), 10U);
  EXPECT_EQ(m.reliability[9].parts, 4U);
  EXPECT_DOUBLE_EQ(m.reliability[9].accuracy, 0.75);
  EXPECT_EQ(m.reliability[3].parts, 2U);
  EXPECT_NEAR(m.ece, 0.2 * 4.0 / 6.0 + 0.15 * 2.0 / 6.0, 1e-12);
  PartAssociationMetrics perfect;
  reliabilityOf({1.0, 1.0, 0.0}, {true, true, false}, perfect);
  EXPECT_NEAR(perfect.ece, 0.0, 1e-12) << "certain and right, certain of nothing and wrong: calibrated";
  PartAssociationMetrics none;
  reliabilityOf({}, {}, none);
  EXPECT_TRUE(std::isnan(none.ece));
}

TEST(ReadApples, ReadsTheRunFormat) {
  const test::TempDir dir;
  test::writeFile(dir / "apples.json", R"({"frame":"base","units":"m","apples":[
    {"id":3,"center":[0.1,0.2,0.3],"center_std":[0,0,0],"radius":0.04,"radius_ci":[0.039,0.041],"n_parts":5,"probability":0.97}]})");
  const auto apples = readApples(dir / "apples.json");
  ASSERT_EQ(apples.size(), 1U);
  EXPECT_EQ(apples[0].id, 3);
  EXPECT_DOUBLE_EQ(apples[0].centre.y(), 0.2);
  EXPECT_DOUBLE_EQ(apples[0].probability, 0.97);
  EXPECT_FALSE(apples[0].intervals.has_value()) << "a file with the 90 % radius interval only has no coverage";
  test::writeFile(dir / "intervals.json", R"({"frame":"base","apples":[{"id":1,"center":[0.1,0.2,0.3],"radius":0.04,
    "radius_ci":[0.036,0.045],"radius_ci50":[0.039,0.042],"center_ci":[[0.09,0.19,0.29],[0.11,0.21,0.31]],
    "center_ci50":[[0.095,0.195,0.295],[0.105,0.205,0.305]]}]})");
  const auto withIntervals = readApples(dir / "intervals.json");
  ASSERT_TRUE(withIntervals.at(0).intervals.has_value());
  EXPECT_DOUBLE_EQ(withIntervals[0].intervals->radiusLow50, 0.039);
  EXPECT_DOUBLE_EQ(withIntervals[0].intervals->centreHigh90.z(), 0.31);
  expectInputError(dir / "bad.json", R"({"apples":[{"id":1,"center":[0,0,0],"radius":0.04,"radius_ci":[0.03],
    "radius_ci50":[0.039,0.042],"center_ci":[[0,0,0],[0,0,0]],"center_ci50":[[0,0,0],[0,0,0]]}]})",
                   "[low, high]");
}

TEST(ReadApples, BadFilesGiveClearErrors) {
  const test::TempDir dir;
  EXPECT_THROW((void)readApples(dir / "none.json"), core::InputError);
  expectInputError(dir / "a.json", "", "not valid JSON");
  expectInputError(dir / "a.json", R"({"apples":[{"id":1,"center":[0,0,0],"radius":0.04}])",
                   "not valid JSON");  // truncated
  expectInputError(dir / "a.json", R"({"apples":{}})", "'apples' must be an array");
  expectInputError(dir / "a.json", R"({"apples":[{"id":1,"radius":0.04}]})", "center");
  expectInputError(dir / "a.json", R"({"apples":[{"id":1,"center":[0,0],"radius":0.04}]})", "[x, y, z]");
  expectInputError(dir / "a.json", R"({"apples":[{"id":1,"center":[0,0,1e999],"radius":0.04}]})", "number overflow");
  expectInputError(dir / "a.json", R"({"frame":"camera","apples":[]})", "base");
  expectInputError(dir / "gt.json", R"({"apples":[{"id":1}]})", "center", true);
  test::writeFile(dir / "empty.json", R"({"frame":"base","apples":[]})");
  EXPECT_TRUE(readApples(dir / "empty.json").empty());
}

}  // namespace
}  // namespace pomeseg::eval
