#include "engine/segmentation/posterior.h"

#include "engine/core/random.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <unordered_map>

namespace pomeseg::segmentation {
namespace {

std::uint64_t pairKey(std::uint32_t a, std::uint32_t b) {
  return (static_cast<std::uint64_t>(std::min(a, b)) << 32U) | std::max(a, b);
}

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

double percentile(std::vector<double> v, double q) {
  if (v.empty()) {
    return 0.0;
  }
  std::sort(v.begin(), v.end());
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

  // Co-association P_ij over fruit components.
  std::unordered_map<std::uint64_t, std::uint32_t> together;
  for (const Sample& s : samples) {
    for (const auto& g : groups(s)) {
      for (std::size_t a = 0; a < g.size(); ++a) {
        for (std::size_t b = a + 1; b < g.size(); ++b) {
          ++together[pairKey(g[a], g[b])];
        }
      }
    }
    for (std::size_t i = 0; i < parts; ++i) {
      if (s.assignment[i] < 0) {
        post.backgroundProbability[i] += inv;
      }
    }
  }
  for (const auto& [key, count] : together) {
    const double p = count * inv;
    if (p >= 0.01) {
      post.coassociation.emplace_back(static_cast<std::uint32_t>(key >> 32U),
                                      static_cast<std::uint32_t>(key & 0xFFFFFFFFULL), static_cast<float>(p));
    }
  }
  std::sort(post.coassociation.begin(), post.coassociation.end());

  // Point estimate: Σ_{i<j} (δ − P)² = const + Σ_{δ=1} (1 − 2P).
  double best = INFINITY;
  for (std::size_t t = 0; t < samples.size(); ++t) {
    double loss = 0.0;
    for (const auto& g : groups(samples[t])) {
      for (std::size_t a = 0; a < g.size(); ++a) {
        for (std::size_t b = a + 1; b < g.size(); ++b) {
          const auto it = together.find(pairKey(g[a], g[b]));
          const double p = it == together.end() ? 0.0 : it->second * inv;
          loss += 1.0 - 2.0 * p;
        }
      }
    }
    if (loss < best) {
      best = loss;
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
  for (const Sample& s : samples) {
    const auto g = groups(s);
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
    est.radius = percentile(radii, 0.5);  // the posterior median: inside its credible interval, robust to rare outliers
    est.radiusStd = std::sqrt(rVar / denom);
    est.radiusLow = percentile(radii, 0.05);
    est.radiusHigh = percentile(radii, 0.95);
    est.radiusMean = rMean;
    est.radiusQ25 = percentile(radii, 0.25);
    est.radiusQ75 = percentile(radii, 0.75);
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
      est.centreLow[axis] = percentile(values, 0.05);
      est.centreHigh[axis] = percentile(values, 0.95);
      est.centreQ25[axis] = percentile(values, 0.25);
      est.centreQ75[axis] = percentile(values, 0.75);
    }
  }
  return post;
}

}  // namespace pomeseg::segmentation
