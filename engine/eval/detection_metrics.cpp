#include "engine/eval/detection_metrics.h"

#include "engine/core/error.h"
#include "engine/io/json_file.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <numeric>
#include <sstream>
#include <tuple>

namespace pomeseg::eval {
namespace {

/// Mean |diameter error| and mean signed diameter error of `matches` (NaN, NaN when empty).
std::pair<double, double> diameterErrors(const std::vector<Match>& matches) {
  if (matches.empty()) {
    return {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
  }
  double absolute = 0.0;
  double signedSum = 0.0;
  for (const Match& match : matches) {
    absolute += std::abs(match.diameterError);
    signedSum += match.diameterError;
  }
  const auto n = static_cast<double>(matches.size());
  return {absolute / n, signedSum / n};
}

double median(std::vector<double> v) {
  if (v.empty()) {
    return 0.0;
  }
  std::sort(v.begin(), v.end());
  return v.size() % 2 == 1 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

nlohmann::json readJson(const std::filesystem::path& path) {
  return io::readJsonFile(path);
}

Eigen::Vector3d point(const nlohmann::json& j, const std::filesystem::path& path, const std::string& where) {
  if (!j.is_array() || j.size() != 3 || !j[0].is_number() || !j[1].is_number() || !j[2].is_number()) {
    throw core::InputError(path.string(), where + " must be [x, y, z]");
  }
  Eigen::Vector3d p(j[0].get<double>(), j[1].get<double>(), j[2].get<double>());
  if (!p.allFinite()) {
    throw core::InputError(path.string(), where + " must be finite");
  }
  return p;
}

double f1Of(double precision, double recall) {
  return precision + recall > 0.0 ? 2.0 * precision * recall / (precision + recall) : 0.0;
}

}  // namespace

const std::vector<std::pair<double, double>>& visibilityBins() {
  static const std::vector<std::pair<double, double>> bins{{0.0, 0.10}, {0.10, 0.25}, {0.25, 0.50}, {0.50, 1.0}};
  return bins;
}

DetectionMetrics evaluateDetections(const std::vector<PredictedApple>& predicted, const std::vector<TrueApple>& truth,
                                    double minVisible, double matchFraction) {
  DetectionMetrics m;
  m.predictions = predicted.size();
  m.truths = truth.size();
  for (const auto& t : truth) {
    m.visibleTruths += t.visibleFraction >= minVisible ? 1 : 0;
  }
  struct Candidate {
    double distance;
    std::size_t p;
    std::size_t t;
  };
  std::vector<Candidate> candidates;
  for (std::size_t p = 0; p < predicted.size(); ++p) {
    for (std::size_t t = 0; t < truth.size(); ++t) {
      const double d = (predicted[p].centre - truth[t].centre).norm();
      if (d <= matchFraction * truth[t].radius) {
        candidates.push_back({d, p, t});
      }
    }
  }
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& a, const Candidate& b) {
    return a.distance < b.distance || (a.distance == b.distance && (a.p < b.p || (a.p == b.p && a.t < b.t)));
  });
  std::vector<bool> usedP(predicted.size(), false);
  std::vector<bool> usedT(truth.size(), false);
  std::vector<double> centre;
  std::vector<double> radius;
  for (const auto& c : candidates) {
    if (usedP[c.p] || usedT[c.t]) {
      continue;
    }
    usedP[c.p] = usedT[c.t] = true;
    Match match;
    match.predicted = predicted[c.p].id;
    match.truth = truth[c.t].id;
    match.centreError = c.distance;
    match.radiusError = std::abs(predicted[c.p].radius - truth[c.t].radius);
    match.diameterError = 2.0 * (predicted[c.p].radius - truth[c.t].radius);
    match.visibleFraction = truth[c.t].visibleFraction;
    if (const auto& iv = predicted[c.p].intervals) {
      const double r = truth[c.t].radius;
      match.hasIntervals = true;
      match.radiusIn90 = r >= iv->radiusLow90 && r <= iv->radiusHigh90;
      match.radiusIn50 = r >= iv->radiusLow50 && r <= iv->radiusHigh50;
      for (int axis = 0; axis < 3; ++axis) {
        const double x = truth[c.t].centre[axis];
        match.centreAxesIn90 += x >= iv->centreLow90[axis] && x <= iv->centreHigh90[axis] ? 1 : 0;
        match.centreAxesIn50 += x >= iv->centreLow50[axis] && x <= iv->centreHigh50[axis] ? 1 : 0;
      }
    }
    m.matches.push_back(match);
    centre.push_back(c.distance);
    radius.push_back(std::abs(predicted[c.p].radius - truth[c.t].radius));
    ++m.matchedPredictions;
    m.matchedVisible += truth[c.t].visibleFraction >= minVisible ? 1 : 0;
  }
  {
    double r90 = 0.0;
    double r50 = 0.0;
    double c90 = 0.0;
    double c50 = 0.0;
    for (const Match& match : m.matches) {
      if (match.hasIntervals) {
        ++m.intervalMatches;
        r90 += match.radiusIn90 ? 1.0 : 0.0;
        r50 += match.radiusIn50 ? 1.0 : 0.0;
        c90 += match.centreAxesIn90;
        c50 += match.centreAxesIn50;
      }
    }
    const double n = static_cast<double>(m.intervalMatches);
    const double none = std::nan("");
    m.radiusCoverage90 = n > 0 ? r90 / n : none;
    m.radiusCoverage50 = n > 0 ? r50 / n : none;
    m.centreCoverage90 = n > 0 ? c90 / (3 * n) : none;
    m.centreCoverage50 = n > 0 ? c50 / (3 * n) : none;
  }
  m.precision =
      m.predictions > 0 ? static_cast<double>(m.matchedPredictions) / static_cast<double>(m.predictions) : 0.0;
  m.recall = m.visibleTruths > 0 ? static_cast<double>(m.matchedVisible) / static_cast<double>(m.visibleTruths) : 0.0;
  m.f1 = f1Of(m.precision, m.recall);
  m.medianCentreError = median(centre);
  m.medianRadiusError = median(radius);
  std::tie(m.diameterMae, m.diameterBias) = diameterErrors(m.matches);
  m.recallAll = m.truths > 0 ? static_cast<double>(m.matchedPredictions) / static_cast<double>(m.truths) : 0.0;
  m.f1All = f1Of(m.precision, m.recallAll);
  // Per visibility bin: the last bin includes fully visible apples (visible fraction 1).
  const auto& ranges = visibilityBins();
  const auto binOf = [&](double visible) {
    for (std::size_t b = 0; b < ranges.size(); ++b) {
      if (visible < ranges[b].second || b + 1 == ranges.size()) {
        return b;
      }
    }
    return ranges.size() - 1;
  };
  std::vector<std::vector<double>> binCentre(ranges.size());
  std::vector<std::vector<double>> binRadius(ranges.size());
  std::vector<std::vector<Match>> binMatches(ranges.size());
  m.bins.resize(ranges.size());
  for (std::size_t b = 0; b < ranges.size(); ++b) {
    m.bins[b].low = ranges[b].first;
    m.bins[b].high = ranges[b].second;
  }
  for (const auto& t : truth) {
    ++m.bins[binOf(t.visibleFraction)].truths;
  }
  for (const Match& match : m.matches) {
    const auto t = std::find_if(truth.begin(), truth.end(), [&](const TrueApple& a) { return a.id == match.truth; });
    const std::size_t b = binOf(t->visibleFraction);
    ++m.bins[b].matched;
    binCentre[b].push_back(match.centreError);
    binRadius[b].push_back(match.radiusError);
    binMatches[b].push_back(match);
  }
  for (std::size_t b = 0; b < ranges.size(); ++b) {
    VisibilityBin& bin = m.bins[b];
    // An empty bin has no recall (not 0: averaging scenes must leave it out), a bin without a match no error.
    const double undefined = std::numeric_limits<double>::quiet_NaN();
    bin.recall = bin.truths > 0 ? static_cast<double>(bin.matched) / static_cast<double>(bin.truths) : undefined;
    bin.f1 = bin.truths > 0 ? f1Of(m.precision, bin.recall) : undefined;
    bin.medianCentreError = binCentre[b].empty() ? undefined : median(binCentre[b]);
    bin.medianRadiusError = binRadius[b].empty() ? undefined : median(binRadius[b]);
    std::tie(bin.diameterMae, bin.diameterBias) = diameterErrors(binMatches[b]);
  }
  return m;
}

double auroc(const std::vector<double>& scores, const std::vector<bool>& positive) {
  std::vector<std::size_t> order(scores.size());
  std::iota(order.begin(), order.end(), 0U);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return scores[a] < scores[b]; });
  double rankSum = 0.0;
  std::size_t positives = 0;
  for (std::size_t i = 0; i < order.size();) {  // average ranks over ties
    std::size_t j = i;
    while (j < order.size() && scores[order[j]] == scores[order[i]]) {
      ++j;
    }
    const double rank = 0.5 * static_cast<double>(i + j - 1) + 1.0;
    for (std::size_t k = i; k < j; ++k) {
      if (positive[order[k]]) {
        rankSum += rank;
        ++positives;
      }
    }
    i = j;
  }
  const std::size_t negatives = scores.size() - positives;
  if (positives == 0 || negatives == 0) {
    return NAN;
  }
  return (rankSum - static_cast<double>(positives) * (static_cast<double>(positives) + 1.0) / 2.0) /
         (static_cast<double>(positives) * static_cast<double>(negatives));
}

std::vector<PredictedApple> readApples(const std::filesystem::path& path) {
  const nlohmann::json j = readJson(path);
  if (!j.is_object() || !j.contains("apples") || !j["apples"].is_array()) {
    throw core::InputError(path.string(), "field 'apples' must be an array");
  }
  if (j.contains("frame") && j["frame"] != "base") {
    throw core::InputError(path.string(),
                           "field 'frame' is " + j["frame"].dump() + ": evaluation needs apples in base");
  }
  std::vector<PredictedApple> out;
  for (std::size_t i = 0; i < j["apples"].size(); ++i) {
    const auto& a = j["apples"][i];
    const std::string where = "apples[" + std::to_string(i) + "]";
    if (!a.is_object() || !a.contains("center") || !a.contains("radius") || !a["radius"].is_number()) {
      throw core::InputError(path.string(), where + " needs center and radius");
    }
    PredictedApple p;
    p.id = a.value("id", static_cast<int>(i));
    p.centre = point(a["center"], path, where + ".center");
    p.radius = a["radius"].get<double>();
    p.probability = a.value("probability", 1.0);
    if (a.contains("radius_ci") && a.contains("radius_ci50") && a.contains("center_ci") && a.contains("center_ci50")) {
      try {  // credible intervals, when the method gives them (apples.json of DP-GPIS)
        AppleIntervals iv;
        iv.radiusLow90 = a["radius_ci"].at(0).get<double>();
        iv.radiusHigh90 = a["radius_ci"].at(1).get<double>();
        iv.radiusLow50 = a["radius_ci50"].at(0).get<double>();
        iv.radiusHigh50 = a["radius_ci50"].at(1).get<double>();
        iv.centreLow90 = point(a["center_ci"].at(0), path, where + ".center_ci");
        iv.centreHigh90 = point(a["center_ci"].at(1), path, where + ".center_ci");
        iv.centreLow50 = point(a["center_ci50"].at(0), path, where + ".center_ci50");
        iv.centreHigh50 = point(a["center_ci50"].at(1), path, where + ".center_ci50");
        p.intervals = iv;
      } catch (const nlohmann::json::exception&) {
        throw core::InputError(path.string(), where +
                                                  ": radius_ci, radius_ci50, center_ci and center_ci50 must be "
                                                  "[low, high] pairs of numbers / points");
      }
    }
    out.push_back(p);
  }
  return out;
}

std::vector<TrueApple> readTrueApples(const std::filesystem::path& path) {
  const nlohmann::json j = readJson(path);
  if (!j.is_object() || !j.contains("apples") || !j["apples"].is_array()) {
    throw core::InputError(path.string(), "field 'apples' must be an array");
  }
  std::vector<TrueApple> out;
  for (std::size_t i = 0; i < j["apples"].size(); ++i) {
    const auto& a = j["apples"][i];
    const std::string where = "apples[" + std::to_string(i) + "]";
    if (!a.is_object() || !a.contains("center") || !a.contains("radius") || !a["radius"].is_number()) {
      throw core::InputError(path.string(), where + " needs center and radius");
    }
    TrueApple t;
    t.id = a.value("id", static_cast<int>(i));
    t.centre = point(a["center"], path, where + ".center");
    t.radius = a["radius"].get<double>();
    t.visibleFraction = a.value("visible_fraction", 1.0);
    out.push_back(t);
  }
  return out;
}

}  // namespace pomeseg::eval
