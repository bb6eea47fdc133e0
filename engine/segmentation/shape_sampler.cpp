#include "engine/segmentation/shape_sampler.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>

namespace pomeseg::segmentation {
namespace {

using Vector4 = Eigen::Vector4d;
using Matrix4 = Eigen::Matrix4d;

Vector4 toVector(const Sphere& s) {
  return {s.centre.x(), s.centre.y(), s.centre.z(), s.radius};
}

Sphere toSphere(const Vector4& v) {
  return {v.head<3>(), v[3]};
}

/// The proposal Gaussian: mean the sphere fitted to the points (from the tangent sphere of their mean, not from the
/// current sphere), covariance the inverse Gauss–Newton Hessian of the fit with each point weighted by 1 / (σ_f² +
/// σ_n²) (what the GP leaves a point free to move), the radius prior, and a 2 cm centre regulariser (for one patch).
void proposal(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& normalSum, const GpisModel& model,
              Vector4& mean, Matrix4& covariance) {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& p : points) {
    centroid += p;
  }
  centroid /= static_cast<double>(points.size());
  const Eigen::Vector3d n =
      normalSum.norm() > 1e-9 ? Eigen::Vector3d(normalSum.normalized()) : Eigen::Vector3d::UnitZ();
  const Sphere start{centroid - model.radiusPrior * n, model.radiusPrior};
  const Sphere fit = fitSphere(points, normalSum, model, start);
  mean = toVector(fit);
  const double w = 1.0 / (model.signalSigma * model.signalSigma + model.noiseSigma * model.noiseSigma);
  Matrix4 h = Matrix4::Zero();
  for (const auto& p : points) {
    const Eigen::Vector3d d = p - fit.centre;
    const double len = std::max(d.norm(), 1e-9);
    Vector4 j;
    j.head<3>() = -d / len;
    j[3] = -1.0;
    h += w * j * j.transpose();
  }
  h(3, 3) += 1.0 / (model.radiusPriorSigma * model.radiusPriorSigma);
  const double wc = 1.0 / (model.centrePriorSigma * model.centrePriorSigma);
  h.topLeftCorner<3, 3>().diagonal().array() += wc;
  covariance = h.inverse();
  covariance = 0.5 * (covariance + covariance.transpose());
}

double logTarget(const GpisComponent& component, const ShapePrior& prior, const Vector4& theta) {
  const double logR = prior.logRadius(theta[3]);
  const Eigen::Vector3d centre = theta.head<3>();
  if (!std::isfinite(logR) || !prior.centreAllowed(centre) || !component.centreBehindEveryPart(centre)) {
    return -INFINITY;
  }
  const Sphere sphere = toSphere(theta);
  return component.marginalLogLikelihoodAt(sphere) + component.normalLogLikelihood(sphere) + logR +
         prior.logFreeSpace(sphere);
}

}  // namespace

void sampleSphere(GpisComponent& component, const ShapePrior& prior, core::Rng& rng, int randomWalkSteps,
                  ShapeMoves& moves) {
  if (component.empty()) {
    return;
  }
  const std::vector<Eigen::Vector3d> points = component.points();
  Vector4 mean;
  Matrix4 covariance;
  proposal(points, component.normalSum(), prior.model, mean, covariance);
  const Eigen::LLT<Matrix4> llt(covariance);
  if (llt.info() != Eigen::Success) {
    return;
  }
  const Matrix4 l = llt.matrixL();
  const auto gaussian = [&rng] { return Vector4(rng.normal(), rng.normal(), rng.normal(), rng.normal()); };
  Vector4 theta = toVector(component.sphere());
  double current = logTarget(component, prior, theta);
  bool changed = false;
  // Independence proposal N(mean, κ² Σ), κ = 1.5: heavier than the posterior, so the ratio stays bounded.
  constexpr double kappa = 1.5;
  const auto logProposal = [&](const Vector4& x) {
    const Vector4 z = l.triangularView<Eigen::Lower>().solve(x - mean) / kappa;
    return -0.5 * z.squaredNorm();
  };
  {
    const Vector4 candidate = mean + kappa * (l * gaussian());
    const double target = logTarget(component, prior, candidate);
    ++moves.proposed;
    if (std::isfinite(target) &&
        std::log(rng.uniform()) < (target - logProposal(candidate)) - (current - logProposal(theta))) {
      theta = candidate;
      current = target;
      changed = true;
      ++moves.accepted;
    }
  }
  const double scale = 2.38 / 2.0;
  for (int step = 0; step < randomWalkSteps; ++step) {
    const Vector4 candidate = theta + scale * (l * gaussian());
    const double target = logTarget(component, prior, candidate);
    ++moves.proposed;
    if (std::isfinite(target) && std::log(rng.uniform()) < target - current) {
      theta = candidate;
      current = target;
      changed = true;
      ++moves.accepted;
    }
  }
  if (changed) {
    component.setSphere(toSphere(theta));
  }
}

}  // namespace pomeseg::segmentation
