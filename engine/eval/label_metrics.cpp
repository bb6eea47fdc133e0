#include "engine/eval/label_metrics.h"

#include "engine/core/error.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <unordered_map>

namespace pomeseg::eval {
namespace {

using SegmentKey = std::uint32_t;  ///< class << 16 | instance

SegmentKey keyOf(std::uint16_t cls, std::uint16_t instance) {
  return (static_cast<std::uint32_t>(cls) << 16U) | instance;
}

double pairs(double n) {
  return 0.5 * n * (n - 1.0);
}

/// Mann-Whitney AUROC of `score` separating positives from negatives (ties count half).
double auroc(const std::vector<float>& score, const std::vector<bool>& positive) {
  std::vector<std::size_t> order(score.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return score[a] < score[b]; });
  double rankSumPositive = 0.0;
  std::size_t positives = 0;
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i;
    while (j < order.size() && score[order[j]] == score[order[i]]) {
      ++j;
    }
    const double rank = 0.5 * static_cast<double>(i + 1 + j);  // mean 1-based rank of the tie group
    for (std::size_t k = i; k < j; ++k) {
      if (positive[order[k]]) {
        rankSumPositive += rank;
        ++positives;
      }
    }
    i = j;
  }
  const auto negatives = static_cast<double>(order.size() - positives);
  if (positives == 0 || negatives == 0.0) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  const auto p = static_cast<double>(positives);
  return (rankSumPositive - p * (p + 1.0) / 2.0) / (p * negatives);
}

}  // namespace

LabelMetrics evaluateLabels(const core::PointLabels& predicted, const core::PointLabels& truth,
                            const core::ClassTable& table, int reliabilityBins) {
  if (!predicted.valid() || !truth.valid() || predicted.size() != truth.size()) {
    throw core::InputError("labels", "the prediction has " + std::to_string(predicted.size()) +
                                         " points, the ground truth " + std::to_string(truth.size()) +
                                         ": they must label the same cloud in the same order");
  }
  LabelMetrics m;
  const std::size_t n = truth.size();
  std::vector<bool> thing(65536, false);
  std::map<std::uint16_t, std::size_t> classIndex;
  for (const auto& e : table.entries) {
    thing[e.id] = e.things;
    if (e.id != 0) {
      classIndex[e.id] = m.classes.size();
      m.classes.push_back({e.id, e.name});
    }
  }
  // Segments: a thing's instance, or one segment per stuff class (instance ignored).
  const auto segmentOf = [&](std::uint16_t cls, std::uint16_t instance) {
    return keyOf(cls, thing[cls] && instance != 0 ? instance : 0);
  };
  std::unordered_map<SegmentKey, std::size_t> truthSize, predSize;
  std::unordered_map<std::uint64_t, std::size_t> overlap;  // truth key << 32 | pred key
  std::size_t correctClass = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (truth.classes[i] == 0) {
      ++m.ignored;
      continue;
    }
    ++m.points;
    const std::uint16_t tc = truth.classes[i];
    const std::uint16_t pc = predicted.classes[i];
    correctClass += tc == pc ? 1 : 0;
    const auto t = classIndex.find(tc);
    const auto p = classIndex.find(pc);
    if (tc == pc && t != classIndex.end()) {
      ++m.classes[t->second].truePositive;
    } else {
      if (t != classIndex.end()) {
        ++m.classes[t->second].falseNegative;
      }
      if (p != classIndex.end()) {
        ++m.classes[p->second].falsePositive;
      }
    }
    const SegmentKey ts = segmentOf(tc, truth.instances[i]);
    const SegmentKey ps = segmentOf(pc, predicted.instances[i]);
    ++truthSize[ts];
    ++predSize[ps];
    ++overlap[(static_cast<std::uint64_t>(ts) << 32U) | ps];
  }
  m.accuracy = m.points > 0 ? static_cast<double>(correctClass) / static_cast<double>(m.points) : 0.0;
  double iouSum = 0.0;
  int present = 0;
  for (auto& c : m.classes) {
    const std::size_t denominator = c.truePositive + c.falsePositive + c.falseNegative;
    c.iou = denominator > 0 ? static_cast<double>(c.truePositive) / static_cast<double>(denominator)
                            : std::numeric_limits<double>::quiet_NaN();
    if (denominator > 0) {
      iouSum += c.iou;
      ++present;
    }
  }
  m.meanIoU = present > 0 ? iouSum / present : 0.0;

  // Panoptic quality over things: same-class instance pairs with IoU > 0.5 match (uniquely).
  std::unordered_map<SegmentKey, SegmentKey> truthMatch;  // true instance -> predicted instance
  double matchedIou = 0.0;
  const auto isInstance = [&](SegmentKey k) { return (k & 0xFFFFU) != 0 && thing[k >> 16U]; };
  for (const auto& [k, size] : truthSize) {
    m.instancesTrue += isInstance(k) ? 1 : 0;
  }
  for (const auto& [k, size] : predSize) {
    m.instancesPredicted += isInstance(k) ? 1 : 0;
  }
  for (const auto& [pair, inter] : overlap) {
    const auto ts = static_cast<SegmentKey>(pair >> 32U);
    const auto ps = static_cast<SegmentKey>(pair & 0xFFFFFFFFU);
    if (!isInstance(ts) || !isInstance(ps) || (ts >> 16U) != (ps >> 16U)) {
      continue;
    }
    const double iou = static_cast<double>(inter) / static_cast<double>(truthSize[ts] + predSize[ps] - inter);
    if (iou > 0.5) {
      truthMatch[ts] = ps;
      matchedIou += iou;
      ++m.instancesMatched;
    }
  }
  const double tp = static_cast<double>(m.instancesMatched);
  const double fp = static_cast<double>(m.instancesPredicted) - tp;
  const double fn = static_cast<double>(m.instancesTrue) - tp;
  m.segmentationQuality = tp > 0 ? matchedIou / tp : 0.0;
  m.matchedInstanceIoU = m.segmentationQuality;
  m.recognitionQuality = tp + fp + fn > 0 ? tp / (tp + 0.5 * fp + 0.5 * fn) : 0.0;
  m.panopticQuality = m.segmentationQuality * m.recognitionQuality;

  // Adjusted Rand index of the two partitions.
  double sumPairsCells = 0.0;
  for (const auto& [pair, count] : overlap) {
    sumPairsCells += pairs(static_cast<double>(count));
  }
  double sumPairsTruth = 0.0;
  double sumPairsPred = 0.0;
  for (const auto& [k, count] : truthSize) {
    sumPairsTruth += pairs(static_cast<double>(count));
  }
  for (const auto& [k, count] : predSize) {
    sumPairsPred += pairs(static_cast<double>(count));
  }
  const double total = pairs(static_cast<double>(m.points));
  const double expected = total > 0 ? sumPairsTruth * sumPairsPred / total : 0.0;
  const double maximum = 0.5 * (sumPairsTruth + sumPairsPred);
  m.adjustedRandIndex = maximum - expected != 0.0 ? (sumPairsCells - expected) / (maximum - expected) : 1.0;

  // Calibration of the entropy.
  m.hasEntropy = !predicted.entropy.empty();
  if (m.hasEntropy) {
    std::vector<float> score;
    std::vector<bool> wrong;
    score.reserve(m.points);
    wrong.reserve(m.points);
    float top = 0.0F;
    for (std::size_t i = 0; i < n; ++i) {
      if (truth.classes[i] == 0) {
        continue;
      }
      const SegmentKey ts = segmentOf(truth.classes[i], truth.instances[i]);
      const SegmentKey ps = segmentOf(predicted.classes[i], predicted.instances[i]);
      bool isWrong = truth.classes[i] != predicted.classes[i];
      if (!isWrong && isInstance(ts)) {
        const auto match = truthMatch.find(ts);
        isWrong = match == truthMatch.end() || match->second != ps;
      } else if (!isWrong && isInstance(ps)) {
        isWrong = true;  // a true stuff point inside a predicted instance
      }
      score.push_back(predicted.entropy[i]);
      wrong.push_back(isWrong);
      m.wrongPoints += isWrong ? 1 : 0;
      top = std::max(top, predicted.entropy[i]);
    }
    m.entropyAuroc = auroc(score, wrong);
    const int bins = std::max(1, reliabilityBins);
    const double width = top > 0.0F ? static_cast<double>(top) / bins : 1.0;
    m.reliability.resize(static_cast<std::size_t>(bins));
    std::vector<std::size_t> wrongIn(static_cast<std::size_t>(bins), 0);
    std::vector<double> entropySum(static_cast<std::size_t>(bins), 0.0);
    for (std::size_t k = 0; k < score.size(); ++k) {
      const auto b =
          std::min<std::size_t>(static_cast<std::size_t>(score[k] / width), static_cast<std::size_t>(bins - 1));
      ++m.reliability[b].points;
      wrongIn[b] += wrong[k] ? 1 : 0;
      entropySum[b] += score[k];
    }
    for (std::size_t b = 0; b < m.reliability.size(); ++b) {
      auto& bin = m.reliability[b];
      bin.low = static_cast<double>(b) * width;
      bin.high = static_cast<double>(b + 1) * width;
      bin.errorRate = bin.points > 0 ? static_cast<double>(wrongIn[b]) / static_cast<double>(bin.points) : 0.0;
      bin.meanEntropy = bin.points > 0 ? entropySum[b] / static_cast<double>(bin.points) : 0.0;
    }
  }
  return m;
}

}  // namespace pomeseg::eval
