/// @brief NewFruitPredictive: a part's prior predictive as the first part of a new fruit — its likelihood integrated
/// over the sphere prior — and draws of that fruit's sphere from the matching posterior.
#pragma once

#include "engine/core/random.h"
#include "engine/segmentation/part_observation_set.h"
#include "engine/segmentation/shape_prior.h"

#include <cstdint>
#include <vector>

namespace pomeseg::segmentation {

/// log ∫ p(Y_s | c, r) p(c) p(r) dc dr for part s, by quadrature: radius nodes over its prior (±2.5 σ, in steps of
/// σ/2, within the bounds), centre directions over the hemisphere behind the part (the camera sees a fruit's outside,
/// so the centre lies behind the observed surface: angles 0–90° from the inward normal, 7.5° rings), and along each
/// direction the distance ρ from the part integrated in closed form (the residuals are linear in ρ to second order in
/// the patch's extent over the radius). Exact for the model up to the quadrature's resolution (docs/segmentation.md).
///
/// Threading: immutable after construction.
class NewFruitPredictive {
 public:
  NewFruitPredictive(const PartObservationSet& parts, std::uint32_t part, const ShapePrior& prior);

  [[nodiscard]] double logMarginal() const { return logMarginal_; }
  /// A sphere from the posterior of a one-part fruit (a quadrature cell by its weight, jittered within the cell, ρ
  /// from its closed-form Gaussian).
  [[nodiscard]] Sphere draw(core::Rng& rng) const;

 private:
  struct Node {
    double radius = 0.0;
    double radiusStep = 0.0;
    Eigen::Vector3d direction = Eigen::Vector3d::Zero();  ///< unit, from the part into the fruit
    Eigen::Vector3d tangentA = Eigen::Vector3d::Zero();   ///< the cell's jitter directions (unit, ⊥ direction)
    Eigen::Vector3d tangentB = Eigen::Vector3d::Zero();
    double angleStepA = 0.0;  ///< rad: the cell's extent along tangentA and tangentB
    double angleStepB = 0.0;
    double rhoMean = 0.0;
    double rhoSigma = 0.0;
  };
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  std::vector<Node> nodes_;
  std::vector<double> cumulative_;  ///< normalised cumulative weights of nodes_
  double logMarginal_ = 0.0;
};

/// The table of every part's NewFruitPredictive, computed once (in parallel) and shared by the chains.
class NewFruitTable {
 public:
  NewFruitTable(const PartObservationSet& parts, const ShapePrior& prior, int threads = 0);
  [[nodiscard]] const NewFruitPredictive& operator[](std::size_t part) const { return entries_[part]; }
  [[nodiscard]] std::size_t size() const { return entries_.size(); }

 private:
  std::vector<NewFruitPredictive> entries_;
};

}  // namespace pomeseg::segmentation
