#include "engine/segmentation/posterior.h"

#include "engine/core/random.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>

namespace pomeseg::segmentation {
namespace {

/// Parts of each label of a sample.
std::vector<std::vector<std::uint32_t>> groups(const Sample& s) {
  std::vector<std::vector<std::uint32_t>> g(static_cast<std::size_t>(s.components));
  for (std::size_t i = 0; i < s.assignment.size(); ++i) {
    if (s.assignment[i] >= 0) {
      g[static_cast<std::size_t>(s.assignment[i])].push_back(static_cast<std::uint32_t>(i));
    }
  }
  return g;
}

/// The q-quantile of values sorted ascending (linear between order statistics).
double percentileOfSorted(const std::vector<double>& v, double q) {
  if (v.empty()) {
    return 0.0;
  }
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const auto hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

/// Φ⁻¹((j + ½) / 64), j = 0..63: a stratified standard normal sample, the same every run (fine enough for the 5 %
/// and 95 % points).
const std::array<double, 64>& frameQuantiles() {
  static const std::array<double, 64> z = [] {
    std::array<double, 64> out{};
    for (std::size_t j = 0; j < out.size(); ++j) {
      out[j] = core::detail::normalQuantiles()[(2 * j + 1) * 32];
    }
    return out;
  }();
  return z;
}

}  // namespace

std::vector<Sample> withoutClutter(const std::vector<Sample>& samples, const SummaryOptions& options) {
  std::vector<Sample> out;
  out.reserve(samples.size());
  for (const Sample& s : samples) {
    // Parts and points per label, counted from the assignment (not trusting `sizes` to be filled).
    const auto labels = static_cast<std::size_t>(std::max(0, s.components));
    std::vector<int> members(labels, 0);
    std::vector<std::size_t> points(labels, 0);
    for (std::size_t i = 0; i < s.assignment.size(); ++i) {
      const std::int32_t label = s.assignment[i];
      if (label >= 0 && static_cast<std::size_t>(label) < labels) {
        ++members[static_cast<std::size_t>(label)];
        points[static_cast<std::size_t>(label)] += i < options.partPoints.size() ? options.partPoints[i] : 0;
      }
    }
    Sample kept = s;
    kept.spheres.clear();
    kept.sizes.clear();
    std::vector<std::int32_t> relabel(labels, -2);  // −2: not seen yet
    for (std::int32_t& label : kept.assignment) {
      if (label < 0 || static_cast<std::size_t>(label) >= labels) {
        label = -1;
        continue;
      }
      auto& to = relabel[static_cast<std::size_t>(label)];
      if (to == -2) {
        const auto from = static_cast<std::size_t>(label);
        const bool apple =
            members[from] >= options.minParts && (options.partPoints.empty() || points[from] >= options.minPoints);
        to = apple ? static_cast<std::int32_t>(kept.sizes.size()) : -1;
        if (apple) {
          kept.sizes.push_back(members[from]);
          kept.spheres.push_back(from < s.spheres.size() ? s.spheres[from] : Sphere{});
        }
      }
      label = to;
    }
    kept.components = static_cast<int>(kept.sizes.size());
    out.push_back(std::move(kept));
  }
  return out;
}

Posterior summarise(const std::vector<Sample>& samples, std::size_t parts, const SummaryOptions& options) {
  return summarise(withoutClutter(samples, options), parts, options.minParts, options.frameSigma);
}

Posterior summarise(const std::vector<Sample>& samples, std::size_t parts, int minParts, double frameSigma) {
  Posterior post;
  post.samples = samples.size();
  post.object.assign(parts, -1);
  post.cluster.assign(parts, -1);
  post.entropy.assign(parts, 0.0);
  post.backgroundProbability.assign(parts, 0.0);
  if (samples.empty() || parts == 0) {
    return post;
  }
  const double inv = 1.0 / static_cast<double>(samples.size());

  // Co-association P_ij over fruit components, and each sample's Binder loss Σ_{i<j} (δ − P)² = const +
  // Σ_{δ=1} (1 − 2P), part by part: the counts of part i's pairs (i, j > i) over every sample go into a dense row
  // (touched entries only), and each sample adds the terms of its pairs from that row — no hash of pairs, O(Σ |g|²)
  // in all.
  std::vector<std::vector<std::vector<std::uint32_t>>> grouped;
  grouped.reserve(samples.size());
  for (const Sample& s : samples) {
    grouped.push_back(groups(s));  // each group's parts ascending
    for (std::size_t i = 0; i < parts; ++i) {
      if (s.assignment[i] < 0) {
        post.backgroundProbability[i] += inv;
      }
    }
  }
  /// The parts after `part` in its group of sample `t` (empty in the background).
  const auto laterInGroup = [&](std::size_t t, std::uint32_t part) {
    const std::int32_t label = samples[t].assignment[part];
    if (label < 0) {
      return std::pair<const std::uint32_t*, const std::uint32_t*>{nullptr, nullptr};
    }
    const auto& g = grouped[t][static_cast<std::size_t>(label)];
    const auto* const after = std::upper_bound(g.data(), g.data() + g.size(), part);
    return std::pair<const std::uint32_t*, const std::uint32_t*>{after, g.data() + g.size()};
  };
  std::vector<std::uint32_t> together(parts, 0);
  std::vector<std::uint32_t> touched;
  std::vector<double> loss(samples.size(), 0.0);
  for (std::uint32_t i = 0; i < parts; ++i) {
    touched.clear();
    for (std::size_t t = 0; t < samples.size(); ++t) {
      const auto [begin, end] = laterInGroup(t, i);
      for (const auto* j = begin; j != end; ++j) {
        if (together[*j]++ == 0) {
          touched.push_back(*j);
        }
      }
    }
    for (const std::uint32_t j : touched) {
      const double p = together[j] * inv;
      if (p >= 0.01) {
        post.coassociation.emplace_back(i, j, static_cast<float>(p));
      }
    }
    for (std::size_t t = 0; t < samples.size(); ++t) {
      const auto [begin, end] = laterInGroup(t, i);
      for (const auto* j = begin; j != end; ++j) {
        loss[t] += 1.0 - 2.0 * together[*j] * inv;
      }
    }
    for (const std::uint32_t j : touched) {
      together[j] = 0;
    }
  }
  std::sort(post.coassociation.begin(), post.coassociation.end());
  double best = INFINITY;
  for (std::size_t t = 0; t < samples.size(); ++t) {
    if (loss[t] < best) {
      best = loss[t];
      post.chosenSample = static_cast<int>(t);
    }
  }
  post.expectedLoss = best;
  const Sample& chosen = samples[static_cast<std::size_t>(post.chosenSample)];
  const auto chosenGroups = groups(chosen);
  for (std::size_t l = 0; l < chosenGroups.size(); ++l) {
    for (const std::uint32_t p : chosenGroups[l]) {
      post.cluster[p] = static_cast<std::int32_t>(l);
    }
  }
  for (const auto& g : chosenGroups) {
    if (static_cast<int>(g.size()) < minParts) {
      continue;
    }
    ObjectEstimate o;
    o.id = static_cast<int>(post.objects.size());
    o.parts = g;
    for (const std::uint32_t p : g) {
      post.object[p] = o.id;
    }
    post.objects.push_back(std::move(o));
  }

  // Per sample: which point-estimate cluster each label stands for (the one holding more than
  // half of the label's parts; a label merging two clusters evenly stands for neither); per object: the label holding
  // most of its parts.
  const int objects = static_cast<int>(post.objects.size());
  const int clusters = static_cast<int>(chosenGroups.size());
  std::vector<std::vector<double>> counts(
      parts, std::vector<double>(static_cast<std::size_t>(clusters + 2), 0.0));  // clusters, other, bg
  std::vector<std::vector<Sphere>> matched(static_cast<std::size_t>(objects));
  for (std::size_t t = 0; t < samples.size(); ++t) {
    const Sample& s = samples[t];
    const auto& g = grouped[t];
    std::vector<int> labelCluster(g.size(), -1);
    for (std::size_t l = 0; l < g.size(); ++l) {
      std::map<int, int> overlap;
      for (const std::uint32_t p : g[l]) {
        if (post.cluster[p] >= 0) {
          ++overlap[post.cluster[p]];
        }
      }
      int bestCluster = -1;
      int bestCount = 0;
      for (const auto& [c, n] : overlap) {
        if (n > bestCount) {
          bestCluster = c;
          bestCount = n;
        }
      }
      if (bestCluster >= 0 && 2 * bestCount > static_cast<int>(g[l].size())) {
        labelCluster[l] = bestCluster;
      }
    }
    for (int o = 0; o < objects; ++o) {
      std::map<std::int32_t, int> overlap;
      for (const std::uint32_t p : post.objects[static_cast<std::size_t>(o)].parts) {
        if (s.assignment[p] >= 0) {
          ++overlap[s.assignment[p]];
        }
      }
      std::int32_t bestLabel = -1;
      int bestCount = 0;
      for (const auto& [l, c] : overlap) {
        if (c > bestCount) {
          bestLabel = l;
          bestCount = c;
        }
      }
      const auto size = post.objects[static_cast<std::size_t>(o)].parts.size();
      if (bestLabel >= 0 && 2 * static_cast<std::size_t>(bestCount) >= size &&
          s.sizes[static_cast<std::size_t>(bestLabel)] >= minParts) {
        matched[static_cast<std::size_t>(o)].push_back(s.spheres[static_cast<std::size_t>(bestLabel)]);
      }
    }
    for (std::size_t i = 0; i < parts; ++i) {
      const std::int32_t l = s.assignment[i];
      const int bucket =
          l < 0
              ? clusters + 1
              : (labelCluster[static_cast<std::size_t>(l)] >= 0 ? labelCluster[static_cast<std::size_t>(l)] : clusters);
      counts[i][static_cast<std::size_t>(bucket)] += inv;
    }
  }
  post.associationProbability.assign(parts, 1.0);
  for (std::size_t i = 0; i < parts; ++i) {
    const std::int32_t own = post.cluster[i];
    post.associationProbability[i] =
        counts[i][own >= 0 ? static_cast<std::size_t>(own) : static_cast<std::size_t>(clusters + 1)];
    double h = 0.0;
    for (const double p : counts[i]) {
      if (p > 0.0) {
        h -= p * std::log2(p);
      }
    }
    post.entropy[i] = h;
  }
  for (int o = 0; o < objects; ++o) {
    ObjectEstimate& est = post.objects[static_cast<std::size_t>(o)];
    const auto& spheres = matched[static_cast<std::size_t>(o)];
    est.probability = static_cast<double>(spheres.size()) * inv;
    if (spheres.empty()) {
      const Sphere& s = chosen.spheres[static_cast<std::size_t>(chosen.assignment[est.parts.front()])];
      est.centre = est.centreLow = est.centreHigh = est.centreQ25 = est.centreQ75 = s.centre;
      est.radius = est.radiusLow = est.radiusHigh = est.radiusMean = est.radiusQ25 = est.radiusQ75 = s.radius;
      continue;
    }
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    std::vector<double> radii;
    for (const Sphere& s : spheres) {
      mean += s.centre;
      radii.push_back(s.radius);
    }
    mean /= static_cast<double>(spheres.size());
    Eigen::Vector3d var = Eigen::Vector3d::Zero();
    double rMean = 0.0;
    for (const Sphere& s : spheres) {
      var += (s.centre - mean).cwiseAbs2();
      rMean += s.radius;
    }
    rMean /= static_cast<double>(spheres.size());
    double rVar = 0.0;
    for (const double r : radii) {
      rVar += (r - rMean) * (r - rMean);
    }
    const double denom = std::max<double>(1.0, static_cast<double>(spheres.size()) - 1.0);
    est.centre = mean;
    est.centreStd = (var / denom + Eigen::Vector3d::Constant(frameSigma * frameSigma)).cwiseSqrt();
    std::sort(radii.begin(), radii.end());  // once, for every quantile below
    est.radius =
        percentileOfSorted(radii, 0.5);  // the posterior median: inside its credible interval, robust to rare outliers
    est.radiusStd = std::sqrt(rVar / denom);
    est.radiusLow = percentileOfSorted(radii, 0.05);
    est.radiusHigh = percentileOfSorted(radii, 0.95);
    est.radiusMean = rMean;
    est.radiusQ25 = percentileOfSorted(radii, 0.25);
    est.radiusQ75 = percentileOfSorted(radii, 0.75);
    for (int axis = 0; axis < 3; ++axis) {
      std::vector<double> values;
      for (const Sphere& s : spheres) {
        if (frameSigma > 0.0) {
          for (const double z : frameQuantiles()) {
            values.push_back(s.centre[axis] + frameSigma * z);
          }
        } else {
          values.push_back(s.centre[axis]);
        }
      }
      std::sort(values.begin(), values.end());
      est.centreLow[axis] = percentileOfSorted(values, 0.05);
      est.centreHigh[axis] = percentileOfSorted(values, 0.95);
      est.centreQ25[axis] = percentileOfSorted(values, 0.25);
      est.centreQ75[axis] = percentileOfSorted(values, 0.75);
    }
  }
  return post;
}

}  // namespace pomeseg::segmentation
