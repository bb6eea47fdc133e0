#include "engine/eval/part_metrics.h"

#include "engine/core/error.h"
#include "engine/eval/detection_metrics.h"
#include "engine/io/cloud_reader.h"
#include "engine/io/json_file.h"

#include <nlohmann/json.hpp>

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
  const auto* label = map.cloud.field("label");
  const auto* part = map.cloud.field("part");
  if (label == nullptr || part == nullptr) {
    return std::nullopt;
  }
  const std::size_t n = seg["parts"].size();
  std::vector<std::map<int, std::size_t>> votes(n);
  for (std::size_t i = 0; i < map.cloud.size(); ++i) {
    const auto p = static_cast<long>(std::lround(part->values[i]));
    if (p >= 0 && static_cast<std::size_t>(p) < n) {
      ++votes[static_cast<std::size_t>(p)][static_cast<int>(std::lround(label->values[i]))];
    }
  }
  std::vector<int> truth(n, 0);
  std::map<int, std::map<int, std::size_t>> objectVotes;
  std::vector<int> object(n, -1);
  std::vector<double> entropy(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    truth[i] = majority(votes[i]);
    object[i] = seg["parts"][i].value("cluster", seg["parts"][i].value("object", -1));
    entropy[i] = seg["parts"][i].value("entropy", 0.0);
    if (object[i] >= 0) {
      for (const auto& [l, c] : votes[i]) {
        objectVotes[object[i]][l] += c;
      }
    }
  }
  PartAssociationMetrics m;
  std::vector<bool> wrong;
  std::vector<double> scores;
  double sumWrong = 0.0;
  double sumRight = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (votes[i].empty()) {
      continue;
    }
    const bool apple = appleIds.count(truth[i]) != 0;
    bool isWrong = false;
    if (apple) {
      isWrong = object[i] < 0 || majority(objectVotes[object[i]]) != truth[i];
    } else {
      isWrong = object[i] >= 0;
    }
    ++m.parts;
    m.wrong += isWrong ? 1 : 0;
    wrong.push_back(isWrong);
    scores.push_back(entropy[i]);
    (isWrong ? sumWrong : sumRight) += entropy[i];
  }
  m.auroc = auroc(scores, wrong);
  m.meanEntropyWrong = m.wrong > 0 ? sumWrong / static_cast<double>(m.wrong) : 0.0;
  m.meanEntropyCorrect = m.parts > m.wrong ? sumRight / static_cast<double>(m.parts - m.wrong) : 0.0;
  return m;
}

}  // namespace pomeseg::eval
