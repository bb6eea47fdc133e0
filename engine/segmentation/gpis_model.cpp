#include "engine/segmentation/gpis_model.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>

namespace pomeseg::segmentation {

double GpisModel::kernel(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const {
  return signalSigma * signalSigma * std::exp(-(a - b).squaredNorm() / (2.0 * lengthScale * lengthScale));
}

Eigen::MatrixXd GpisModel::covariance(const std::vector<Eigen::Vector3d>& a,
                                      const std::vector<Eigen::Vector3d>& b) const {
  Eigen::MatrixXd k(static_cast<Eigen::Index>(a.size()), static_cast<Eigen::Index>(b.size()));
  const double s2 = signalSigma * signalSigma;
  const double inv = -1.0 / (2.0 * lengthScale * lengthScale);
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (std::size_t j = 0; j < b.size(); ++j) {
      k(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = s2 * std::exp(inv * (a[i] - b[j]).squaredNorm());
    }
  }
  return k;
}

Eigen::MatrixXd GpisModel::covarianceWithNoise(const std::vector<Eigen::Vector3d>& a) const {
  Eigen::MatrixXd k = covariance(a, a);
  k.diagonal().array() += noiseSigma * noiseSigma;
  return k;
}

double GpisModel::kernelReach() const {
  return lengthScale * std::sqrt(2.0 * std::log(1e12));
}

Sphere fitSphere(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& meanNormal, const GpisModel& model,
                 const Sphere& start) {
  if (points.empty()) {
    return start;
  }
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : points) {
    mean += p;
  }
  mean /= static_cast<double>(points.size());
  const Eigen::Vector3d n =
      meanNormal.norm() > 1e-9 ? Eigen::Vector3d(meanNormal.normalized()) : Eigen::Vector3d::UnitZ();
  Sphere s = start;
  const double wn = 1.0 / (model.noiseSigma * model.noiseSigma);
  const double wr = 1.0 / (model.radiusPriorSigma * model.radiusPriorSigma);
  const double wc = 1.0 / (model.centrePriorSigma * model.centrePriorSigma);
  for (int it = 0; it < 8; ++it) {
    // Parameters θ = (c, r). Residuals: e_i = |x_i − c| − r; r − r₀; c − (mean − r n).
    Eigen::Matrix4d h = Eigen::Matrix4d::Zero();
    Eigen::Vector4d g = Eigen::Vector4d::Zero();
    for (const auto& p : points) {
      const Eigen::Vector3d d = p - s.centre;
      const double len = std::max(d.norm(), 1e-9);
      const double e = len - s.radius;
      Eigen::Vector4d j;
      j.head<3>() = -d / len;
      j[3] = -1.0;
      h += wn * j * j.transpose();
      g += wn * e * j;
    }
    {
      Eigen::Vector4d j = Eigen::Vector4d::Zero();
      j[3] = 1.0;
      h += wr * j * j.transpose();
      g += wr * (s.radius - model.radiusPrior) * j;
    }
    {
      const Eigen::Vector3d e = s.centre - (mean - s.radius * n);
      Eigen::Matrix<double, 3, 4> j = Eigen::Matrix<double, 3, 4>::Zero();
      j.leftCols<3>().setIdentity();
      j.col(3) = n;
      h += wc * j.transpose() * j;
      g += wc * j.transpose() * e;
    }
    const Eigen::Vector4d step = -h.ldlt().solve(g);
    if (!step.allFinite()) {
      break;
    }
    s.centre += step.head<3>();
    s.radius = std::clamp(s.radius + step[3], model.minRadius, model.maxRadius);
    if (step.norm() < 1e-7) {
      break;
    }
  }
  return s;
}

}  // namespace pomeseg::segmentation
