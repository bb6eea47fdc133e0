/// @brief GPIS model settings and the sphere-prior Gaussian process pieces (kernel, prior mean, sphere fit).
#pragma once

#include <Eigen/Core>

#include <vector>

namespace pomeseg::segmentation {

/// One fruit's implicit surface f(x), f = 0 on the skin, negative inside, as a GP whose prior
/// mean is the signed distance to a sphere (Martens et al. 2017) and whose covariance is
/// squared-exponential: k(x, x') = σ_f² exp(−|x − x'|² / (2ℓ²)).
struct GpisModel {
  double lengthScale = 0.015;  ///< ℓ (m): shape detail the GP may add to the sphere
  double signalSigma = 0.004;  ///< σ_f (m): how far the skin may depart from the sphere
  double noiseSigma = 0.002;   ///< σ_n (m): SR300 noise at 0.3–0.5 m plus voxel quantisation
  double radiusPrior = 0.04;   ///< m: apples 35–45 mm
  /// m: the spread of one block's fruit (simulator U(35, 45 mm): 2.9 mm; a real Fuji block: 2–3 mm;
  /// docs/segmentation.md)
  double radiusPriorSigma = 0.003;
  double minRadius = 0.02;  ///< a fitted sphere is kept within [minRadius, maxRadius]
  double maxRadius = 0.07;
  /// κ of the parts' normals about their fruit's sphere normal (von Mises–Fisher; normal_likelihood.h); 0: the normals
  /// say nothing beyond which side of a part a fruit's centre is (the model before 2026-12-25).
  double normalConcentration = 0.0;
  double centrePriorSigma = 0.02;  ///< m: small components' centre near "inward along the mean normal"

  [[nodiscard]] double kernel(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const;
  /// Covariance between two point sets (rows × cols); `noise` adds σ_n² on the diagonal (same set).
  [[nodiscard]] Eigen::MatrixXd covariance(const std::vector<Eigen::Vector3d>& a,
                                           const std::vector<Eigen::Vector3d>& b) const;
  [[nodiscard]] Eigen::MatrixXd covarianceWithNoise(const std::vector<Eigen::Vector3d>& a) const;
  /// Beyond this distance the kernel is below 1e-12 σ_f²: the GP term can be dropped exactly
  /// (to double precision).
  [[nodiscard]] double kernelReach() const;
};

struct Sphere {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double radius = 0.04;
  /// Signed distance (prior mean m(x)): negative inside.
  [[nodiscard]] double signedDistance(const Eigen::Vector3d& x) const { return (x - centre).norm() - radius; }
};

/// MAP sphere through surface points: Σ (|x − c| − r)² / σ_n² + (r − r₀)² / σ_r² + |c − c₀|² / σ_c²,
/// where c₀ = mean point − r · mean outward normal (what one patch of a sphere implies). A few
/// Gauss–Newton steps from `start`; the radius is kept within the model's bounds.
[[nodiscard]] Sphere fitSphere(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& meanNormal,
                               const GpisModel& model, const Sphere& start);

}  // namespace pomeseg::segmentation
