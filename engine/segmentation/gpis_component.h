/// @brief GpisComponent: one fruit hypothesis — a sphere-prior GP over the observations of its parts.
#pragma once

#include "engine/segmentation/gpis_model.h"
#include "engine/segmentation/incremental_cholesky.h"
#include "engine/segmentation/part_observation_set.h"

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace pomeseg::segmentation {

/// Holds the factor of C = K(X, X) + σ_n² I over its observations X and α = L⁻¹ r, r = y − m(X) (the
/// targets y are 0 on the skin unless a part carries values). Scoring a part appends its block on trial (O(n² m));
/// adding commits it; removing updates the factor by rank-one updates (O(n² m)); a new sphere needs only α again
/// (O(n²)): the covariance does not depend on the sphere.
///
/// In *naive reference* mode (benchmarks and tests only) every score, add and remove refactors
/// the covariance from scratch, as a textbook implementation would; results are the same to
/// rounding.
///
/// Threading: not thread-safe, not even its const scoring (predictiveLogLikelihood keeps the block it computed for
/// add); owned by one sampler chain.
class GpisComponent {
 public:
  GpisComponent(const GpisModel& model, const PartObservationSet& observations, bool naiveReference = false);

  void setNaiveReference(bool naive);
  [[nodiscard]] bool naiveReference() const { return naive_; }

  /// log p(Y_s | D_k): the part's predictive likelihood under this component.
  [[nodiscard]] double predictiveLogLikelihood(std::uint32_t part) const;
  /// log p(Y_s) under the prior GP of this component's sphere (no data): the cheap term for parts
  /// beyond the kernel's reach of every observation.
  [[nodiscard]] double priorLogLikelihood(std::uint32_t part) const;

  void add(std::uint32_t part);
  void remove(std::uint32_t part);
  /// Re-estimates the sphere (MAP with the radius prior) and refreshes α.
  void refitSphere();
  void setSphere(const Sphere& sphere);

  /// log p(D_k) (marginal likelihood of all its observations).
  [[nodiscard]] double marginalLogLikelihood() const;
  /// log p(D_k | sphere) for another sphere: O(n²), the factor does not depend on the sphere.
  [[nodiscard]] double marginalLogLikelihoodAt(const Sphere& sphere) const;
  /// Whether `centre` lies behind every part (on the inner side of each part's outward normal): the camera sees a
  /// fruit's outside, so a sphere whose centre is in front of one of its parts cannot have produced it.
  [[nodiscard]] bool centreBehindEveryPart(const Eigen::Vector3d& centre) const;
  /// Σ of its parts' outward normals (the direction a fit starts from).
  [[nodiscard]] const Eigen::Vector3d& normalSum() const { return normalSum_; }
  /// Σ over the parts of normalLogRatio at `sphere` (0 with the model's κ at 0): the normals' factor of the fruit's
  /// likelihood, which the GP marginals above leave out.
  [[nodiscard]] double normalLogLikelihood(const Sphere& sphere) const;

  [[nodiscard]] const std::vector<std::uint32_t>& parts() const { return parts_; }
  [[nodiscard]] std::size_t partCount() const { return parts_.size(); }
  [[nodiscard]] bool empty() const { return parts_.empty(); }
  [[nodiscard]] const Sphere& sphere() const { return sphere_; }
  [[nodiscard]] Eigen::Index observationCount() const { return chol_.size(); }
  /// Whether any observation lies within the kernel's reach of the part.
  [[nodiscard]] bool withinReach(std::uint32_t part) const;
  /// All observation points (for surfaces and tests).
  [[nodiscard]] std::vector<Eigen::Vector3d> points() const;
  /// α = L⁻¹ r for the current sphere.
  [[nodiscard]] const Eigen::VectorXd& alpha() const { return alpha_; }
  [[nodiscard]] const IncrementalCholesky& factor() const { return chol_; }

 private:
  void refreshAlpha();
  void refactorFromScratch();
  /// log N(0 − m(X); 0, K(X, X) + σ_n² I), factored densely.
  [[nodiscard]] double denseMarginalLogLikelihood(const std::vector<Eigen::Vector3d>& x,
                                                  const std::vector<double>& y) const;
  /// y − m(x) for the current sphere; `y` empty: 0 (the skin).
  [[nodiscard]] Eigen::VectorXd residuals(const std::vector<Eigen::Vector3d>& x, const std::vector<double>& y) const;

  const GpisModel* model_;
  const PartObservationSet* observations_;
  std::vector<std::uint32_t> parts_;
  std::vector<Eigen::Index> starts_;  ///< first observation row of each part (parallel to parts_)
  std::vector<Eigen::Vector3d> x_;
  std::vector<double> y_;  ///< observed values, parallel to x_ (0 on the skin)
  IncrementalCholesky chol_;
  Eigen::VectorXd alpha_;
  Sphere sphere_;
  Eigen::Vector3d normalSum_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d lo_ = Eigen::Vector3d::Constant(1e30);  ///< observation bounds (for reach tests)
  Eigen::Vector3d hi_ = Eigen::Vector3d::Constant(-1e30);
  bool naive_ = false;
  /// The factor block of the last part scored by predictiveLogLikelihood, kept so that add() of that part commits it
  /// instead of computing it again (the part usually joins a component it was just scored against). Valid while the
  /// factor is unchanged since (factorVersion_).
  struct TrialBlock {
    bool valid = false;
    std::uint32_t part = 0;
    std::uint64_t factorVersion = 0;
    Eigen::MatrixXd l21;
    Eigen::MatrixXd l22;
  };
  mutable TrialBlock trial_;
  std::uint64_t factorVersion_ = 0;  ///< changes whenever the factor does
};

}  // namespace pomeseg::segmentation
