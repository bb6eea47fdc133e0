#include "engine/segmentation/part_observation_set.h"

#include <Eigen/Cholesky>

#include <cmath>

namespace pomeseg::segmentation {

PartObservationSet::PartObservationSet(std::vector<PartObservation> parts, const GpisModel& model)
    : parts_(std::move(parts)) {
  own_.reserve(parts_.size());
  ownL_.reserve(parts_.size());
  for (const auto& p : parts_) {
    own_.push_back(model.covarianceWithNoise(p.points));
    const Eigen::LLT<Eigen::MatrixXd> llt(own_.back());
    ownL_.push_back(llt.matrixL());
    double h = 0.0;
    for (Eigen::Index i = 0; i < ownL_.back().rows(); ++i) {
      h += std::log(ownL_.back()(i, i));
    }
    ownHalfLogDet_.push_back(h);
  }
}

}  // namespace pomeseg::segmentation
