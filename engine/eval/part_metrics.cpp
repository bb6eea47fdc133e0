#include "engine/eval/part_metrics.h"

#include "engine/core/error.h"
#include "engine/eval/detection_metrics.h"
#include "engine/io/cloud_reader.h"
#include "engine/io/json_file.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

namespace pomeseg::eval {
namespace {

nlohmann::json readJson(const std::filesystem::path& path) {
  return io::readJsonFile(path);
}

int majority(const std::map<int, std::size_t>& votes) {
  int best = 0;
  std::size_t count = 0;
  for (const auto& [value, n] : votes) {
    if (n > count) {
      best = value;
      count = n;
    }
  }
  return best;
}

}  // namespace

PartAssociationMetrics partAssociations(const core::PointCloud& map, const std::vector<std::int32_t>& partCluster,
                                        const std::vector<double>& partEntropy, const std::set<int>& appleIds,
                                        const std::vector<double>& associationProbability) {
  const auto* label = map.field("label");
  const auto* part = map.field("part");
  if (label == nullptr || part == nullptr) {
    throw core::InputError("map", "needs per-point \"label\" and \"part\" fields to score part associations");
  }
  const std::size_t n = partCluster.size();
  std::vector<std::map<int, std::size_t>> votes(n);
  for (std::size_t i = 0; i < map.size(); ++i) {
    const auto p = static_cast<long>(std::lround(part->values[i]));
    if (p >= 0 && static_cast<std::size_t>(p) < n) {
      ++votes[static_cast<std::size_t>(p)][static_cast<int>(std::lround(label->values[i]))];
    }
  }
  std::vector<int> truth(n, 0);
  std::map<int, std::map<int, std::size_t>> objectVotes;
  for (std::size_t i = 0; i < n; ++i) {
    truth[i] = majority(votes[i]);
    if (partCluster[i] >= 0) {
      for (const auto& [l, c] : votes[i]) {
        objectVotes[partCluster[i]][l] += c;
      }
    }
  }
  PartAssociationMetrics m;
  std::vector<bool> wrong;
  std::vector<bool> right;
  std::vector<double> confidence;
  std::vector<double> scores;
  double sumWrong = 0.0;
  double sumRight = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (votes[i].empty()) {
      continue;
    }
    const bool apple = appleIds.count(truth[i]) != 0;
    const bool isWrong =
        apple ? partCluster[i] < 0 || majority(objectVotes[partCluster[i]]) != truth[i] : partCluster[i] >= 0;
    const double entropy = i < partEntropy.size() ? partEntropy[i] : 0.0;
    ++m.parts;
    m.wrong += isWrong ? 1 : 0;
    wrong.push_back(isWrong);
    scores.push_back(entropy);
    if (i < associationProbability.size()) {
      confidence.push_back(associationProbability[i]);
      right.push_back(!isWrong);
    }
    (isWrong ? sumWrong : sumRight) += entropy;
  }
  m.auroc = auroc(scores, wrong);
  m.meanEntropyWrong = m.wrong > 0 ? sumWrong / static_cast<double>(m.wrong) : 0.0;
  m.meanEntropyCorrect = m.parts > m.wrong ? sumRight / static_cast<double>(m.parts - m.wrong) : 0.0;
  reliabilityOf(confidence, right, m);
  return m;
}

void reliabilityOf(const std::vector<double>& confidence, const std::vector<bool>& right, PartAssociationMetrics& m) {
  constexpr int kBins = 10;
  m.reliability.clear();
  for (int b = 0; b < kBins; ++b) {
    m.reliability.push_back({b / static_cast<double>(kBins), (b + 1) / static_cast<double>(kBins), 0, 0.0, 0.0});
  }
  for (std::size_t i = 0; i < confidence.size(); ++i) {
    const int b = std::clamp(static_cast<int>(confidence[i] * kBins), 0, kBins - 1);
    CalibrationBin& bin = m.reliability[static_cast<std::size_t>(b)];
    ++bin.parts;
    bin.meanConfidence += confidence[i];
    bin.accuracy += right[i] ? 1.0 : 0.0;
  }
  for (CalibrationBin& bin : m.reliability) {
    if (bin.parts > 0) {
      bin.meanConfidence /= static_cast<double>(bin.parts);
      bin.accuracy /= static_cast<double>(bin.parts);
    }
  }
  m.ece = expectedCalibrationError(m.reliability);
}

void poolCalibrationBins(std::vector<CalibrationBin>& pooled, const std::vector<CalibrationBin>& more) {
  if (pooled.empty()) {
    pooled = more;
    return;
  }
  for (std::size_t k = 0; k < pooled.size() && k < more.size(); ++k) {
    CalibrationBin& p = pooled[k];
    const CalibrationBin& m = more[k];
    const auto n = static_cast<double>(p.parts + m.parts);
    if (n > 0.0) {
      p.meanConfidence =
          (p.meanConfidence * static_cast<double>(p.parts) + m.meanConfidence * static_cast<double>(m.parts)) / n;
      p.accuracy = (p.accuracy * static_cast<double>(p.parts) + m.accuracy * static_cast<double>(m.parts)) / n;
    }
    p.parts += m.parts;
  }
}

double expectedCalibrationError(const std::vector<CalibrationBin>& bins) {
  double parts = 0.0;
  double gap = 0.0;
  for (const CalibrationBin& b : bins) {
    parts += static_cast<double>(b.parts);
    gap += static_cast<double>(b.parts) * std::abs(b.accuracy - b.meanConfidence);
  }
  return parts > 0.0 ? gap / parts : std::nan("");
}

std::optional<PartAssociationMetrics> evaluatePartAssociations(const std::filesystem::path& run,
                                                               const std::filesystem::path& sceneGt) {
  const nlohmann::json seg = readJson(run / "segmentation.json");
  const nlohmann::json gt = readJson(sceneGt);
  if (!seg.contains("parts") || !seg["parts"].is_array() || seg["parts"].empty() ||
      !seg["parts"][0].contains("entropy")) {
    return std::nullopt;
  }
  std::set<int> appleIds;
  if (gt.contains("instances") && gt["instances"].is_array()) {
    for (const auto& i : gt["instances"]) {
      if (i.value("class", std::string()) == "apple") {
        appleIds.insert(i.value("id", -1));
      }
    }
  } else if (gt.contains("apples")) {
    for (const auto& a : gt["apples"]) {
      appleIds.insert(a.value("id", -1));
    }
  }
  const io::LoadedCloud map = io::readCloud(run / "map.pcd");
  if (map.cloud.field("label") == nullptr || map.cloud.field("part") == nullptr) {
    return std::nullopt;
  }
  std::vector<std::int32_t> cluster;
  std::vector<double> entropy;
  std::vector<double> probability;
  for (const auto& p : seg["parts"]) {
    cluster.push_back(p.value("cluster", p.value("object", -1)));
    entropy.push_back(p.value("entropy", 0.0));
    if (p.contains("association_probability") && p["association_probability"].is_number()) {
      probability.push_back(p["association_probability"].get<double>());
    }
  }
  if (probability.size() != cluster.size()) {
    probability.clear();  // an older run: no calibration figures
  }
  return partAssociations(map.cloud, cluster, entropy, appleIds, probability);
}

}  // namespace pomeseg::eval
