// Label metrics against hand-computed values: IoU per class, PQ / SQ / RQ, ARI, entropy AUROC
// and the reliability table.
#include "engine/eval/label_metrics.h"

#include "engine/core/error.h"

#include <gtest/gtest.h>

#include <cmath>

namespace pomeseg::eval {
namespace {

core::PointLabels make(std::vector<std::uint16_t> classes, std::vector<std::uint16_t> instances,
                       std::vector<float> entropy = {}) {
  core::PointLabels l;
  l.classes = std::move(classes);
  l.instances = std::move(instances);
  l.entropy = std::move(entropy);
  return l;
}

const ClassIoU& classNamed(const LabelMetrics& m, const std::string& name) {
  for (const auto& c : m.classes) {
    if (c.name == name) {
      return c;
    }
  }
  throw std::runtime_error("no class " + name);
}

TEST(LabelMetrics, IdenticalLabellingsScorePerfectly) {
  const auto l = make({1, 1, 1, 2, 2, 5, 0}, {3, 3, 4, 0, 0, 0, 0});
  const LabelMetrics m = evaluateLabels(l, l, core::ClassTable::standard());
  EXPECT_EQ(m.points, 6U);
  EXPECT_EQ(m.ignored, 1U);
  EXPECT_DOUBLE_EQ(m.meanIoU, 1.0);
  EXPECT_DOUBLE_EQ(m.accuracy, 1.0);
  EXPECT_EQ(m.instancesTrue, 2U);
  EXPECT_EQ(m.instancesMatched, 2U);
  EXPECT_DOUBLE_EQ(m.panopticQuality, 1.0);
  EXPECT_DOUBLE_EQ(m.adjustedRandIndex, 1.0);
  EXPECT_TRUE(std::isnan(classNamed(m, "branch").iou)) << "absent from both: not counted";
}

TEST(LabelMetrics, HandComputedClassAndInstanceFigures) {
  // Truth: apple 1 on points 0-3, apple 2 on 4-5, leaves 6-9.
  const auto truth = make({1, 1, 1, 1, 1, 1, 2, 2, 2, 2}, {1, 1, 1, 1, 2, 2, 0, 0, 0, 0});
  // Prediction: apple A = 0-2 (IoU 3/4 with apple 1), apple B = 3-6 (IoU 2/5 with apple 2: no
  // match), leaves 7-9.
  const auto predicted = make({1, 1, 1, 1, 1, 1, 1, 2, 2, 2}, {7, 7, 7, 8, 8, 8, 8, 0, 0, 0},
                              {0.1F, 0.1F, 0.1F, 0.9F, 0.8F, 0.7F, 0.95F, 0.2F, 0.1F, 0.1F});
  const LabelMetrics m = evaluateLabels(predicted, truth, core::ClassTable::standard(), 2);
  // Apple: TP 6, FP 1 (point 6), FN 0 -> 6/7. Leaf: TP 3, FN 1 -> 3/4.
  EXPECT_NEAR(classNamed(m, "apple").iou, 6.0 / 7.0, 1e-12);
  EXPECT_NEAR(classNamed(m, "leaf").iou, 0.75, 1e-12);
  EXPECT_NEAR(m.meanIoU, (6.0 / 7.0 + 0.75) / 2.0, 1e-12);
  EXPECT_NEAR(m.accuracy, 0.9, 1e-12);
  // One match (IoU 0.75): TP 1, FP 1, FN 1 -> RQ 0.5, SQ 0.75, PQ 0.375.
  EXPECT_EQ(m.instancesMatched, 1U);
  EXPECT_NEAR(m.recognitionQuality, 0.5, 1e-12);
  EXPECT_NEAR(m.segmentationQuality, 0.75, 1e-12);
  EXPECT_NEAR(m.panopticQuality, 0.375, 1e-12);
  // ARI by hand. Truth segments {0-3}, {4,5}, {6-9}; predicted {0-2}, {3-6}, {7-9}.
  // Cells: 3, 1, 2, 1, 3 -> sum C(n,2) = 3+0+1+0+3 = 7; truth 6+1+6 = 13; pred 3+6+3 = 12;
  // C(10,2) = 45; expected 13*12/45; max 12.5.
  const double expected = 13.0 * 12.0 / 45.0;
  EXPECT_NEAR(m.adjustedRandIndex, (7.0 - expected) / (12.5 - expected), 1e-12);
  // Wrong points: 3 (apple 1 outside its match), 4, 5 (apple 2 unmatched), 6 (leaf as apple).
  EXPECT_EQ(m.wrongPoints, 4U);
  // Entropies of wrong points 0.9, 0.8, 0.7, 0.95 are all above the right ones: AUROC 1.
  EXPECT_DOUBLE_EQ(m.entropyAuroc, 1.0);
  ASSERT_EQ(m.reliability.size(), 2U);
  EXPECT_EQ(m.reliability[0].points, 6U);
  EXPECT_DOUBLE_EQ(m.reliability[0].errorRate, 0.0);
  EXPECT_EQ(m.reliability[1].points, 4U);
  EXPECT_DOUBLE_EQ(m.reliability[1].errorRate, 1.0);
}

TEST(LabelMetrics, MismatchedSizesAreAnError) {
  EXPECT_THROW((void)evaluateLabels(make({1, 1}, {1, 1}), make({1}, {1}), core::ClassTable::standard()),
               core::InputError);
  const LabelMetrics none = evaluateLabels(make({}, {}), make({}, {}), core::ClassTable::standard());
  EXPECT_EQ(none.points, 0U);
}

}  // namespace
}  // namespace pomeseg::eval
