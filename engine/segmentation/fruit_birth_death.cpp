#include "engine/segmentation/fruit_birth_death.h"

#include "engine/segmentation/cell_key.h"
#include "engine/segmentation/log_math.h"
#include "engine/segmentation/sampler.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <math.h>

namespace pomeseg::segmentation {
namespace {

constexpr double kMinInclusion = 1e-3;
/// A one-part posterior's draws keep the radius within ±2.5 σ_r of the prior's mean, jittered by a quarter σ_r
/// (NewFruitPredictive): no draw falls outside.
constexpr double kDrawRadiusReach = 2.75;

}  // namespace

PartGrid::PartGrid(const PartObservationSet& parts, double cell) : parts_(parts), cell_(cell) {
  for (std::uint32_t i = 0; i < parts.size(); ++i) {
    cells_[cellKey(parts[i].centroid, cell_)].push_back(i);
  }
}

void PartGrid::near(const Eigen::Vector3d& centre, double reach, std::vector<std::uint32_t>& out) const {
  out.clear();
  for (int dx = -1; dx <= 1; ++dx) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dz = -1; dz <= 1; ++dz) {
        const auto it = cells_.find(cellKey(centre, cell_, Eigen::Vector3i(dx, dy, dz)));
        if (it == cells_.end()) {
          continue;
        }
        for (const std::uint32_t part : it->second) {
          if ((parts_[part].centroid - centre).norm() <= reach) {
            out.push_back(part);
          }
        }
      }
    }
  }
  std::sort(out.begin(), out.end());
}

FruitBirthDeath::FruitBirthDeath(const PartObservationSet& parts, const ShapePrior& prior, const GpisModel& model,
                                 std::shared_ptr<const NewFruitTable> newFruit, const BirthDeathModel& weights)
    : parts_(parts),
      prior_(prior),
      model_(model),
      newFruit_(std::move(newFruit)),
      weights_(weights),
      grid_(parts, model.maxRadius + weights.cutoff) {}

double FruitBirthDeath::backgroundLogLikelihood(std::uint32_t part) const {
  return weights_.backgroundPerObservation * static_cast<double>(parts_[part].points.size());
}

double FruitBirthDeath::logInclusion(std::uint32_t part, const Sphere& sphere) const {
  const double logit = priorPartLogLikelihood(parts_, part, sphere, model_) - backgroundLogLikelihood(part);
  const double p = 1.0 / (1.0 + std::exp(-std::clamp(logit, -700.0, 700.0)));
  return std::log(std::clamp(p, kMinInclusion, 1.0 - kMinInclusion));
}

double FruitBirthDeath::logAnchorDensity(std::uint32_t anchor, const Sphere& sphere) const {
  const double logR = prior_.logRadius(sphere.radius);
  const double reach = kDrawRadiusReach * model_.radiusPriorSigma;
  if (!std::isfinite(logR) || std::abs(sphere.radius - model_.radiusPrior) > reach ||
      !centreBehind(parts_[anchor], sphere.centre) || !std::isfinite((*newFruit_)[anchor].logMarginal())) {
    return -std::numeric_limits<double>::infinity();
  }
  return priorPartLogLikelihood(parts_, anchor, sphere, model_) + prior_.logDensity(sphere) -
         (*newFruit_)[anchor].logMarginal();
}

template <typename InBackground>
FruitBirthDeath::Candidates FruitBirthDeath::candidates(const Sphere& sphere, const InBackground& inBackground) const {
  std::vector<std::uint32_t> nearby;
  grid_.near(sphere.centre, sphere.radius + weights_.cutoff, nearby);
  Candidates out;
  for (const std::uint32_t j : nearby) {
    if (inBackground(j) && std::abs(sphere.signedDistance(parts_[j].centroid)) <= weights_.cutoff &&
        centreBehind(parts_[j], sphere.centre)) {
      out.parts.push_back(j);
      out.logInclusion.push_back(logInclusion(j, sphere));
    }
  }
  return out;
}

double FruitBirthDeath::logBirthProposal(const std::vector<std::uint32_t>& members, const Sphere& sphere,
                                         const Candidates& candidates, int backgroundCount) const {
  double inclusionSum = 0.0;                                 // Σ_{j ∈ C} log b_j
  std::vector<double> memberInclusion(members.size(), 0.0);  // log π_a for members in C, 0 otherwise
  std::vector<bool> memberInCandidates(members.size(), false);
  for (std::size_t k = 0; k < candidates.parts.size(); ++k) {
    const std::uint32_t j = candidates.parts[k];
    const double logPi = candidates.logInclusion[k];
    const auto it = std::lower_bound(members.begin(), members.end(), j);
    if (it != members.end() && *it == j) {
      const auto index = static_cast<std::size_t>(it - members.begin());
      memberInclusion[index] = logPi;
      memberInCandidates[index] = true;
      inclusionSum += logPi;
    } else {
      inclusionSum += std::log1p(-std::exp(logPi));
    }
  }
  const auto outside = std::count(memberInCandidates.begin(), memberInCandidates.end(), false);
  if (outside > 1) {
    return -std::numeric_limits<double>::infinity();  // no anchor reaches every other member
  }
  std::vector<double> anchorTerms;
  for (std::size_t a = 0; a < members.size(); ++a) {
    if (outside == 1 && memberInCandidates[a]) {
      continue;  // the one member outside C(s) must be the anchor
    }
    anchorTerms.push_back(logAnchorDensity(members[a], sphere) + inclusionSum - memberInclusion[a]);
  }
  return -std::log(static_cast<double>(backgroundCount)) + logSumExp(anchorTerms);
}

double FruitBirthDeath::logJointGain(const GpisComponent& fruit, int backgroundCount) const {
  const Sphere& s = fruit.sphere();
  if (!prior_.centreAllowed(s.centre) || !fruit.centreBehindEveryPart(s.centre)) {
    return -std::numeric_limits<double>::infinity();
  }
  const auto size = static_cast<double>(fruit.partCount());
  const double beta = weights_.backgroundWeight;
  double gain = std::log(weights_.concentration) + logGamma(size) + logGamma(backgroundCount + beta) -
                logGamma(backgroundCount + size + beta);
  gain += fruit.marginalLogLikelihood() + fruit.normalLogLikelihood(s) + prior_.logDensity(s) + prior_.logFreeSpace(s);
  for (const std::uint32_t part : fruit.parts()) {
    gain -= backgroundLogLikelihood(part);
  }
  return gain;
}

std::optional<FruitBirthDeath::Birth> FruitBirthDeath::tryBirth(const std::vector<std::int32_t>& assign,
                                                                const std::vector<std::uint32_t>& background,
                                                                int fruits, core::Rng& rng,
                                                                BirthDeathMoves& moves) const {
  if (background.empty()) {
    return std::nullopt;
  }
  ++moves.births;
  const std::uint32_t anchor =
      background[static_cast<std::size_t>(rng.integer(0, static_cast<std::int64_t>(background.size()) - 1))];
  const Sphere sphere = (*newFruit_)[anchor].draw(rng);
  if (!std::isfinite(logAnchorDensity(anchor, sphere))) {
    return std::nullopt;
  }
  const auto inBackground = [&](std::uint32_t j) { return assign[j] < 0; };
  const Candidates near = candidates(sphere, inBackground);
  Birth birth;
  for (std::size_t k = 0; k < near.parts.size(); ++k) {
    const std::uint32_t j = near.parts[k];
    if (j != anchor && rng.uniform() < std::exp(near.logInclusion[k])) {
      birth.parts.push_back(j);
    }
  }
  birth.parts.insert(std::lower_bound(birth.parts.begin(), birth.parts.end(), anchor), anchor);
  const int backgroundCount = static_cast<int>(background.size());
  const double forward = logBirthProposal(birth.parts, sphere, near, backgroundCount);
  birth.component = std::make_unique<GpisComponent>(model_, parts_);
  for (const std::uint32_t part : birth.parts) {
    birth.component->add(part);
  }
  birth.component->setSphere(sphere);
  const double gain = logJointGain(*birth.component, backgroundCount - static_cast<int>(birth.parts.size()));
  const double reverse = -std::log(static_cast<double>(fruits + 1));
  const double logRatio = gain + reverse - forward;
  if (!(std::log(rng.uniform()) < logRatio)) {
    return std::nullopt;
  }
  ++moves.birthsAccepted;
  return birth;
}

bool FruitBirthDeath::tryDeath(const std::vector<std::int32_t>& assign, std::int32_t slot, const GpisComponent& fruit,
                               int backgroundCount, int fruits, core::Rng& rng, BirthDeathMoves& moves) const {
  ++moves.deaths;
  std::vector<std::uint32_t> members = fruit.parts();
  std::sort(members.begin(), members.end());
  const int backgroundAfter = backgroundCount + static_cast<int>(members.size());
  const auto inBackground = [&](std::uint32_t j) { return assign[j] < 0 || assign[j] == slot; };
  const double forward =
      logBirthProposal(members, fruit.sphere(), candidates(fruit.sphere(), inBackground), backgroundAfter);
  const double gain = logJointGain(fruit, backgroundCount);
  const double reverse = -std::log(static_cast<double>(fruits));
  const double logRatio = forward - gain - reverse;
  if (!(std::log(rng.uniform()) < logRatio)) {
    return false;
  }
  ++moves.deathsAccepted;
  return true;
}

}  // namespace pomeseg::segmentation
