#include "engine/segmentation/new_fruit.h"

#include "engine/perception/point_search.h"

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

}  // namespace

NewFruitPredictive::NewFruitPredictive(const PartObservationSet& parts, std::uint32_t part, const ShapePrior& prior) {
  const PartObservation& obs = parts[part];
  const auto m = static_cast<Eigen::Index>(obs.points.size());
  origin_ = obs.centroid;
  const Eigen::Vector3d inward =
      obs.normal.norm() > 1e-9 ? Eigen::Vector3d(-obs.normal.normalized()) : Eigen::Vector3d(-Eigen::Vector3d::UnitZ());
  const Eigen::Vector3d e1 = inward.unitOrthogonal();
  const Eigen::Vector3d e2 = inward.cross(e1);
  const auto lower = parts.ownFactor(part).triangularView<Eigen::Lower>();
  const double constant = -parts.ownHalfLogDet(part) - static_cast<double>(m) * kHalfLog2Pi + prior.logCentre();
  const double sigmaR = prior.model.radiusPriorSigma;
  const double dPhi = 0.5 * kPi / kRings;
  std::vector<double> logWeights;
  Eigen::VectorXd b(m);
  Eigen::VectorXd q(m);
  for (double z = -kRadiusHalfRange; z <= kRadiusHalfRange + 1e-9; z += kRadiusStep) {
    const double r = prior.model.radiusPrior + z * sigmaR;
    const double logR = prior.logRadius(r);
    if (!std::isfinite(logR)) {
      continue;
    }
    const double dr = kRadiusStep * sigmaR;
    for (int ring = 0; ring < kRings; ++ring) {
      const double phi = (ring + 0.5) * dPhi;
      const int around = std::max(1, static_cast<int>(std::lround(2.0 * kPi * std::sin(phi) / dPhi)));
      const double dPsi = 2.0 * kPi / around;
      for (int a = 0; a < around; ++a) {
        const double psi = (a + 0.5 * (ring % 2 + 1)) * dPsi;
        const Eigen::Vector3d radial = std::cos(psi) * e1 + std::sin(psi) * e2;
        const Eigen::Vector3d v = std::cos(phi) * inward + std::sin(phi) * radial;
        // Residuals e(ρ) = r − |x − (p + ρ v)| at ρ = r, and their slope in ρ.
        const Eigen::Vector3d c = origin_ + r * v;
        for (Eigen::Index j = 0; j < m; ++j) {
          const Eigen::Vector3d d = obs.points[static_cast<std::size_t>(j)] - c;
          const double len = std::max(d.norm(), 1e-12);
          b[j] = r - len;
          q[j] = d.dot(v) / len;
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
        const double cell = std::log(std::sin(phi) * dPhi * dPsi * dr);
        logWeights.push_back(-0.5 * quadratic + 0.5 * std::log(2.0 * kPi / kk) + 2.0 * std::log(rho) + logR + cell +
                             constant);
        Node node;
        node.radius = r;
        node.radiusStep = dr;
        node.direction = v;
        node.tangentA = (-std::sin(phi) * inward + std::cos(phi) * radial).normalized();
        node.tangentB = v.cross(node.tangentA).normalized();
        node.angleStepA = dPhi;
        node.angleStepB = dPsi * std::sin(phi);
        node.rhoMean = rho;
        node.rhoSigma = 1.0 / std::sqrt(kk);
        nodes_.push_back(node);
      }
    }
  }
  if (nodes_.empty()) {
    logMarginal_ = -std::numeric_limits<double>::infinity();
    return;
  }
  const double top = *std::max_element(logWeights.begin(), logWeights.end());
  double sum = 0.0;
  cumulative_.reserve(logWeights.size());
  for (const double w : logWeights) {
    sum += std::exp(w - top);
    cumulative_.push_back(sum);
  }
  for (double& c : cumulative_) {
    c /= sum;
  }
  logMarginal_ = top + std::log(sum);
}

Sphere NewFruitPredictive::draw(core::Rng& rng) const {
  if (nodes_.empty()) {
    return {origin_, 0.04};
  }
  const double u = rng.uniform();
  const auto it = std::lower_bound(cumulative_.begin(), cumulative_.end(), u);
  const Node& n = nodes_[std::min(static_cast<std::size_t>(it - cumulative_.begin()), nodes_.size() - 1)];
  const double r = n.radius + (rng.uniform() - 0.5) * n.radiusStep;
  const double a = (rng.uniform() - 0.5) * n.angleStepA;
  const double b = (rng.uniform() - 0.5) * n.angleStepB;
  const Eigen::Vector3d v = (n.direction + a * n.tangentA + b * n.tangentB).normalized();
  const double rho = std::max(1e-3, n.rhoMean + (r - n.radius) + n.rhoSigma * rng.normal());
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
