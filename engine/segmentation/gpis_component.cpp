#include "engine/segmentation/gpis_component.h"

#include "engine/segmentation/normal_likelihood.h"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace pomeseg::segmentation {
namespace {

const double kHalfLog2Pi = 0.5 * std::log(2.0 * std::numbers::pi);

/// The part's observed values after `values` (0 for a part without: its points are on the skin).
void appendValues(const PartObservation& part, std::vector<double>& values) {
  for (std::size_t i = 0; i < part.points.size(); ++i) {
    values.push_back(i < part.values.size() ? part.values[i] : 0.0);
  }
}

}  // namespace

GpisComponent::GpisComponent(const GpisModel& model, const PartObservationSet& observations, bool naiveReference)
    : model_(&model), observations_(&observations), naive_(naiveReference) {}

void GpisComponent::setNaiveReference(bool naive) {
  naive_ = naive;
}

void GpisComponent::refactorFromScratch() {
  chol_.clear();
  if (!x_.empty()) {
    Eigen::MatrixXd c = model_->covarianceWithNoise(x_);
    if (!chol_.append(Eigen::MatrixXd(0, c.rows()), c)) {
      c.diagonal().array() += 1e-9;
      chol_.append(Eigen::MatrixXd(0, c.rows()), c);
    }
  }
}

double GpisComponent::denseMarginalLogLikelihood(const std::vector<Eigen::Vector3d>& x,
                                                 const std::vector<double>& y) const {
  if (x.empty()) {
    return 0.0;
  }
  const Eigen::LLT<Eigen::MatrixXd> llt(model_->covarianceWithNoise(x));
  Eigen::VectorXd e = residuals(x, y);
  llt.matrixL().solveInPlace(e);
  const Eigen::MatrixXd& l = llt.matrixLLT();
  double halfLogDet = 0.0;
  for (Eigen::Index i = 0; i < l.rows(); ++i) {
    halfLogDet += std::log(l(i, i));
  }
  return -0.5 * e.squaredNorm() - halfLogDet - static_cast<double>(e.size()) * kHalfLog2Pi;
}

Eigen::VectorXd GpisComponent::residuals(const std::vector<Eigen::Vector3d>& x, const std::vector<double>& y) const {
  Eigen::VectorXd r(static_cast<Eigen::Index>(x.size()));
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double value = i < y.size() ? y[i] : 0.0;
    r[static_cast<Eigen::Index>(i)] = value - sphere_.signedDistance(x[i]);  // y − m(x)
  }
  return r;
}

void GpisComponent::refreshAlpha() {
  alpha_ = residuals(x_, y_);
  chol_.solveLowerVector(alpha_);
}

bool GpisComponent::withinReach(std::uint32_t part) const {
  if (x_.empty()) {
    return false;
  }
  const double reach = model_->kernelReach();
  for (const auto& p : (*observations_)[part].points) {
    if ((p.array() >= lo_.array() - reach).all() && (p.array() <= hi_.array() + reach).all()) {
      return true;
    }
  }
  return false;
}

double GpisComponent::priorLogLikelihood(std::uint32_t part) const {
  const auto& obs = (*observations_)[part];
  Eigen::VectorXd e = residuals(obs.points, obs.values);
  observations_->ownFactor(part).triangularView<Eigen::Lower>().solveInPlace(e);
  return -0.5 * e.squaredNorm() - observations_->ownHalfLogDet(part) - static_cast<double>(e.size()) * kHalfLog2Pi;
}

double GpisComponent::predictiveLogLikelihood(std::uint32_t part) const {
  if (naive_) {
    const auto& obs = (*observations_)[part];
    std::vector<Eigen::Vector3d> joint = x_;
    joint.insert(joint.end(), obs.points.begin(), obs.points.end());
    std::vector<double> values = y_;
    appendValues(obs, values);
    return denseMarginalLogLikelihood(joint, values) - denseMarginalLogLikelihood(x_, y_);
  }
  if (!withinReach(part)) {
    return priorLogLikelihood(part);  // K(X, X_s) vanishes to double precision
  }
  const auto& obs = (*observations_)[part];
  const Eigen::MatrixXd cross = model_->covariance(x_, obs.points);
  Eigen::MatrixXd l21;
  Eigen::MatrixXd l22;
  if (!trialAppend(chol_, cross, observations_->ownCovariance(part), l21, l22)) {
    return priorLogLikelihood(part);
  }
  Eigen::VectorXd e = residuals(obs.points, obs.values) - l21 * alpha_;
  l22.triangularView<Eigen::Lower>().solveInPlace(e);
  double halfLogDet = 0.0;
  for (Eigen::Index i = 0; i < l22.rows(); ++i) {
    halfLogDet += std::log(l22(i, i));
  }
  trial_.valid = true;
  trial_.part = part;
  trial_.factorVersion = factorVersion_;
  trial_.l21.swap(l21);
  trial_.l22.swap(l22);
  return -0.5 * e.squaredNorm() - halfLogDet - static_cast<double>(e.size()) * kHalfLog2Pi;
}

void GpisComponent::add(std::uint32_t part) {
  const auto& obs = (*observations_)[part];
  if (!naive_ && trial_.valid && trial_.part == part && trial_.factorVersion == factorVersion_) {
    chol_.commit(trial_.l21, trial_.l22);  // the block its score computed: the same as append's
  } else if (!naive_) {
    const Eigen::MatrixXd cross = model_->covariance(x_, obs.points);
    if (!chol_.append(cross, observations_->ownCovariance(part))) {
      // Numerically coincident observations: add a little jitter to the part's own block.
      Eigen::MatrixXd own = observations_->ownCovariance(part);
      own.diagonal().array() += 1e-9;
      chol_.append(cross, own);
    }
  }
  trial_.valid = false;
  ++factorVersion_;
  parts_.push_back(part);
  starts_.push_back(static_cast<Eigen::Index>(x_.size()));
  for (const auto& p : obs.points) {
    x_.push_back(p);
    lo_ = lo_.cwiseMin(p);
    hi_ = hi_.cwiseMax(p);
  }
  appendValues(obs, y_);
  normalSum_ += obs.normal;
  if (naive_) {
    refactorFromScratch();
  }
  if (parts_.size() == 1) {
    // A new component: the sphere tangent to the part, of the prior radius.
    sphere_.radius = model_->radiusPrior;
    sphere_.centre = obs.centroid - model_->radiusPrior * obs.normal;
  }
  refreshAlpha();
}

void GpisComponent::remove(std::uint32_t part) {
  const auto it = std::find(parts_.begin(), parts_.end(), part);
  if (it == parts_.end()) {
    return;
  }
  const auto index = static_cast<std::size_t>(it - parts_.begin());
  const Eigen::Index start = starts_[index];
  const auto count = static_cast<Eigen::Index>((*observations_)[part].points.size());
  x_.erase(x_.begin() + start, x_.begin() + start + count);
  y_.erase(y_.begin() + start, y_.begin() + start + count);
  if (naive_) {
    refactorFromScratch();
  } else {
    chol_.remove(start, count);
  }
  trial_.valid = false;
  ++factorVersion_;
  parts_.erase(it);
  starts_.erase(starts_.begin() + static_cast<std::ptrdiff_t>(index));
  for (std::size_t k = index; k < starts_.size(); ++k) {
    starts_[k] -= count;
  }
  normalSum_ -= (*observations_)[part].normal;
  lo_ = Eigen::Vector3d::Constant(1e30);
  hi_ = Eigen::Vector3d::Constant(-1e30);
  for (const auto& p : x_) {
    lo_ = lo_.cwiseMin(p);
    hi_ = hi_.cwiseMax(p);
  }
  if (!x_.empty()) {
    refreshAlpha();
  } else {
    alpha_.resize(0);
  }
}

void GpisComponent::refitSphere() {
  if (x_.empty()) {
    return;
  }
  sphere_ = fitSphere(x_, normalSum_, *model_, sphere_);
  refreshAlpha();
}

void GpisComponent::setSphere(const Sphere& sphere) {
  sphere_ = sphere;
  refreshAlpha();
}

double GpisComponent::normalLogLikelihood(const Sphere& sphere) const {
  if (model_->normalConcentration <= 0.0) {
    return 0.0;
  }
  double sum = 0.0;
  for (const std::uint32_t part : parts_) {
    sum += normalLogRatio((*observations_)[part], sphere, model_->normalConcentration);
  }
  return sum;
}

double GpisComponent::marginalLogLikelihood() const {
  if (x_.empty()) {
    return 0.0;
  }
  return -0.5 * alpha_.squaredNorm() - chol_.halfLogDet() - static_cast<double>(x_.size()) * kHalfLog2Pi;
}

double GpisComponent::marginalLogLikelihoodAt(const Sphere& sphere) const {
  if (x_.empty()) {
    return 0.0;
  }
  Eigen::VectorXd e(static_cast<Eigen::Index>(x_.size()));
  for (std::size_t i = 0; i < x_.size(); ++i) {
    e[static_cast<Eigen::Index>(i)] = y_[i] - sphere.signedDistance(x_[i]);
  }
  chol_.solveLowerVector(e);
  return -0.5 * e.squaredNorm() - chol_.halfLogDet() - static_cast<double>(x_.size()) * kHalfLog2Pi;
}

bool GpisComponent::centreBehindEveryPart(const Eigen::Vector3d& centre) const {
  for (const std::uint32_t part : parts_) {
    if (!centreBehind((*observations_)[part], centre)) {
      return false;
    }
  }
  return true;
}

std::vector<Eigen::Vector3d> GpisComponent::points() const {
  return x_;
}

}  // namespace pomeseg::segmentation
