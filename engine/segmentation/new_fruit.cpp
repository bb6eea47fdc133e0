#include "engine/segmentation/new_fruit.h"

#include "engine/perception/point_search.h"
#include "engine/segmentation/normal_likelihood.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>

namespace pomeseg::segmentation {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr int kRings = 12;                ///< over 0–90° from the inward normal: 7.5° rings
constexpr double kRadiusHalfRange = 2.5;  ///< radius nodes over ±2.5 σ_r ...
constexpr double kRadiusStep = 0.5;       ///< ... in steps of σ_r / 2
const double kHalfLog2Pi = 0.5 * std::log(2.0 * kPi);
constexpr double kRingStep = 0.5 * kPi / kRings;

/// Directions in ring `ring` (their count) and the angles of direction `a` of it.
int directionsInRing(int ring) {
  const double phi = (ring + 0.5) * kRingStep;
  return std::max(1, static_cast<int>(std::lround(2.0 * kPi * std::sin(phi) / kRingStep)));
}

/// The quadrature's directions in the part's frame — the same for every part and radius, so their sines and cosines
/// are computed once: direction = cos φ · inward + sin φ (cos ψ e1 + sin ψ e2), and the log of its cell's solid angle.
struct RingDirection {
  double cosPhi;
  double sinPhi;
  double cosPsi;
  double sinPsi;
  double logCell;  ///< log(sin φ dφ dψ)
  int ring;
  int around;
};

const std::vector<RingDirection>& ringDirections() {
  static const std::vector<RingDirection> table = [] {
    std::vector<RingDirection> out;
    for (int ring = 0; ring < kRings; ++ring) {
      const double phi = (ring + 0.5) * kRingStep;
      const int around = directionsInRing(ring);
      const double dPsi = 2.0 * kPi / around;
      for (int a = 0; a < around; ++a) {
        const double psi = (a + 0.5 * (ring % 2 + 1)) * dPsi;
        out.push_back({std::cos(phi), std::sin(phi), std::cos(psi), std::sin(psi),
                       std::log(std::sin(phi) * kRingStep * dPsi), ring, a});
      }
    }
    return out;
  }();
  return table;
}

}  // namespace

NewFruitPredictive::NewFruitPredictive(const PartObservationSet& parts, std::uint32_t part, const ShapePrior& prior) {
  const PartObservation& obs = parts[part];
  const auto m = static_cast<Eigen::Index>(obs.points.size());
  origin_ = obs.centroid;
  inward_ =
      obs.normal.norm() > 1e-9 ? Eigen::Vector3d(-obs.normal.normalized()) : Eigen::Vector3d(-Eigen::Vector3d::UnitZ());
  e1_ = inward_.unitOrthogonal();
  e2_ = inward_.cross(e1_);
  const auto lower = parts.ownFactor(part).triangularView<Eigen::Lower>();
  const double constant = -parts.ownHalfLogDet(part) - static_cast<double>(m) * kHalfLog2Pi + prior.logCentre();
  const double sigmaR = prior.model.radiusPriorSigma;
  radiusStep_ = kRadiusStep * sigmaR;
  const double logRadiusCell = std::log(radiusStep_);
  // The normal's factor (normal_likelihood.h) at a centre along v: the sphere's normal at the centroid is −v and the
  // part's normal is −inward, so n·u = cos φ, the same along the whole ray.
  const double kappa = prior.model.normalConcentration;
  std::vector<double> logWeights;
  Eigen::VectorXd b(m);
  Eigen::VectorXd q(m);
  for (double z = -kRadiusHalfRange; z <= kRadiusHalfRange + 1e-9; z += kRadiusStep) {
    const double r = prior.model.radiusPrior + z * sigmaR;
    const double logR = prior.logRadius(r);
    if (!std::isfinite(logR)) {
      continue;
    }
    const auto radiusIndex = static_cast<std::uint8_t>(radii_.size());
    radii_.push_back(r);
    for (const RingDirection& d : ringDirections()) {
      const Eigen::Vector3d v = d.cosPhi * inward_ + d.sinPhi * (d.cosPsi * e1_ + d.sinPsi * e2_);
      // Residuals e(ρ) = r − |x − (p + ρ v)| at ρ = r, and their slope in ρ.
      const Eigen::Vector3d c = origin_ + r * v;
      for (Eigen::Index j = 0; j < m; ++j) {
        const Eigen::Vector3d delta = obs.points[static_cast<std::size_t>(j)] - c;
        const double len = std::max(delta.norm(), 1e-12);
        b[j] = r - len;
        q[j] = delta.dot(v) / len;
      }
      lower.solveInPlace(b);
      lower.solveInPlace(q);
      const double kk = q.squaredNorm();
      if (kk < 1e-300) {
        continue;
      }
      const double hk = b.dot(q);
      const double shift = -hk / kk;
      const double rho = r + shift;
      if (rho <= 0.0) {
        continue;
      }
      const double quadratic = b.squaredNorm() - hk * hk / kk;
      logWeights.push_back(-0.5 * quadratic + 0.5 * std::log(2.0 * kPi / kk) + 2.0 * std::log(rho) + logR + d.logCell +
                           logRadiusCell + constant + normalLogRatioAt(d.cosPhi, kappa));
      Node node;
      node.rhoMean = static_cast<float>(rho);
      node.rhoSigma = static_cast<float>(1.0 / std::sqrt(kk));
      node.around = static_cast<std::uint16_t>(d.around);
      node.radiusIndex = radiusIndex;
      node.ring = static_cast<std::uint8_t>(d.ring);
      nodes_.push_back(node);
    }
  }
  if (nodes_.empty()) {
    logMarginal_ = -std::numeric_limits<double>::infinity();
    return;
  }
  const double top = *std::max_element(logWeights.begin(), logWeights.end());
  double sum = 0.0;
  for (const double w : logWeights) {
    sum += std::exp(w - top);
  }
  logMarginal_ = top + std::log(sum);
  // Only the nodes a draw can pick are kept: those below 1e-12 of the largest weight hold less than 2e-9 of the mass
  // together (at most ~2000 nodes), so dropping them changes no draw measurably and the table of a 2000-part frame
  // shrinks from about a gigabyte to a few megabytes.
  constexpr double kNegligible = -27.6;  // log 1e-12
  std::vector<Node> kept;
  std::vector<double> keptCumulative;
  double keptSum = 0.0;
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    if (logWeights[i] - top < kNegligible) {
      continue;
    }
    keptSum += std::exp(logWeights[i] - top);
    kept.push_back(nodes_[i]);
    keptCumulative.push_back(keptSum);
  }
  cumulative_.reserve(keptCumulative.size());
  for (const double c : keptCumulative) {
    cumulative_.push_back(static_cast<float>(c / keptSum));
  }
  nodes_ = std::move(kept);
  nodes_.shrink_to_fit();
}

Eigen::Vector3d NewFruitPredictive::direction(int ring, int a) const {
  const double phi = (ring + 0.5) * kRingStep;
  const double dPsi = 2.0 * kPi / directionsInRing(ring);
  const double psi = (a + 0.5 * (ring % 2 + 1)) * dPsi;
  const Eigen::Vector3d radial = std::cos(psi) * e1_ + std::sin(psi) * e2_;
  return std::cos(phi) * inward_ + std::sin(phi) * radial;
}

Sphere NewFruitPredictive::draw(core::Rng& rng) const {
  if (nodes_.empty()) {
    return {origin_, 0.04};
  }
  const auto u = static_cast<float>(rng.uniform());
  const auto it = std::lower_bound(cumulative_.begin(), cumulative_.end(), u);
  const Node& n = nodes_[std::min(static_cast<std::size_t>(it - cumulative_.begin()), nodes_.size() - 1)];
  const double phi = (n.ring + 0.5) * kRingStep;
  const double dPsi = 2.0 * kPi / directionsInRing(n.ring);
  const double psi = (n.around + 0.5 * (n.ring % 2 + 1)) * dPsi;
  const Eigen::Vector3d radial = std::cos(psi) * e1_ + std::sin(psi) * e2_;
  const Eigen::Vector3d centreDirection = std::cos(phi) * inward_ + std::sin(phi) * radial;
  // Jitter within the cell: along the ring's meridian and along the ring.
  const Eigen::Vector3d tangentA = (-std::sin(phi) * inward_ + std::cos(phi) * radial).normalized();
  const Eigen::Vector3d tangentB = centreDirection.cross(tangentA).normalized();
  const double radius = radii_[n.radiusIndex];
  const double r = radius + (rng.uniform() - 0.5) * radiusStep_;
  const double a = (rng.uniform() - 0.5) * kRingStep;
  const double b = (rng.uniform() - 0.5) * dPsi * std::sin(phi);
  const Eigen::Vector3d v = (centreDirection + a * tangentA + b * tangentB).normalized();
  const double rho = std::max(1e-3, n.rhoMean + (r - radius) + n.rhoSigma * rng.normal());
  return {origin_ + rho * v, r};
}

NewFruitTable::NewFruitTable(const PartObservationSet& parts, const ShapePrior& prior, int threads) {
  std::vector<std::optional<NewFruitPredictive>> slots(parts.size());
  perception::parallelFor(parts.size(), threads, [&](std::size_t begin, std::size_t end, int /*worker*/) {
    for (std::size_t i = begin; i < end; ++i) {
      slots[i].emplace(parts, static_cast<std::uint32_t>(i), prior);
    }
  });
  entries_.reserve(parts.size());
  for (auto& s : slots) {
    entries_.push_back(std::move(*s));
  }
}

}  // namespace pomeseg::segmentation
