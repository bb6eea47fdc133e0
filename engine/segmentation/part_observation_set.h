/// @brief PartObservationSet: every part's observations with their own-covariance factors, shared by all chains.
#pragma once

#include "engine/segmentation/gpis_model.h"
#include "engine/segmentation/part_observations.h"

#include <Eigen/Core>

#include <memory>
#include <vector>

namespace pomeseg::segmentation {

class FreeSpaceMap;

/// Precomputed per part: K(X_s, X_s) + σ_n² I and its Cholesky factor (used by every trial).
/// Threading: immutable once the chains start (setFreeSpace comes before); chains share it.
class PartObservationSet {
 public:
  PartObservationSet(std::vector<PartObservation> parts, const GpisModel& model);

  [[nodiscard]] std::size_t size() const { return parts_.size(); }
  [[nodiscard]] const PartObservation& operator[](std::size_t i) const { return parts_[i]; }
  [[nodiscard]] const Eigen::MatrixXd& ownCovariance(std::size_t i) const { return own_[i]; }
  [[nodiscard]] const Eigen::MatrixXd& ownFactor(std::size_t i) const { return ownL_[i]; }
  [[nodiscard]] double ownHalfLogDet(std::size_t i) const { return ownHalfLogDet_[i]; }
  [[nodiscard]] const std::vector<PartObservation>& parts() const { return parts_; }
  /// What the cameras saw through (the free-space factor of the sampled spheres; null: none). Set before the chains.
  void setFreeSpace(std::shared_ptr<const FreeSpaceMap> map) { freeSpace_ = std::move(map); }
  [[nodiscard]] const std::shared_ptr<const FreeSpaceMap>& freeSpace() const { return freeSpace_; }

 private:
  std::vector<PartObservation> parts_;
  std::vector<Eigen::MatrixXd> own_;
  std::vector<Eigen::MatrixXd> ownL_;
  std::vector<double> ownHalfLogDet_;
  std::shared_ptr<const FreeSpaceMap> freeSpace_;
};

}  // namespace pomeseg::segmentation
