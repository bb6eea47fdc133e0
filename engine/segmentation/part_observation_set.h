/// @brief PartObservationSet: every part's observations with their own-covariance factors, shared by all chains.
#pragma once

#include "engine/segmentation/gpis_model.h"
#include "engine/segmentation/part_observations.h"

#include <Eigen/Core>

#include <vector>

namespace pomeseg::segmentation {

/// Precomputed per part: K(X_s, X_s) + σ_n² I and its Cholesky factor (used by every trial).
/// Threading: immutable after construction; chains share it.
class PartObservationSet {
 public:
  PartObservationSet(std::vector<PartObservation> parts, const GpisModel& model);

  [[nodiscard]] std::size_t size() const { return parts_.size(); }
  [[nodiscard]] const PartObservation& operator[](std::size_t i) const { return parts_[i]; }
  [[nodiscard]] const Eigen::MatrixXd& ownCovariance(std::size_t i) const { return own_[i]; }
  [[nodiscard]] const Eigen::MatrixXd& ownFactor(std::size_t i) const { return ownL_[i]; }
  [[nodiscard]] double ownHalfLogDet(std::size_t i) const { return ownHalfLogDet_[i]; }
  [[nodiscard]] const std::vector<PartObservation>& parts() const { return parts_; }

 private:
  std::vector<PartObservation> parts_;
  std::vector<Eigen::MatrixXd> own_;
  std::vector<Eigen::MatrixXd> ownL_;
  std::vector<double> ownHalfLogDet_;
};

}  // namespace pomeseg::segmentation
