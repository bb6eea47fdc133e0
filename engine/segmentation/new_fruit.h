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
  /// The centre direction of direction `a` of ring `ring` (unit, from the part into the fruit).
  [[nodiscard]] Eigen::Vector3d direction(int ring, int a) const;

  /// One quadrature cell, compactly (a 2000-part frame holds millions): which radius, ring and direction in the ring,
  /// and the closed-form Gaussian of ρ along that direction. draw() recomputes the geometry from the indices.
  struct Node {
    float rhoMean = 0.0F;
    float rhoSigma = 0.0F;
    std::uint16_t around = 0;      ///< index in its ring
    std::uint8_t radiusIndex = 0;  ///< radius = radii_[radiusIndex]
    std::uint8_t ring = 0;
  };
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d inward_ = Eigen::Vector3d::Zero();  ///< −normal: from the part into the fruit
  Eigen::Vector3d e1_ = Eigen::Vector3d::Zero();      ///< ⊥ inward_, with e2_ the frame the directions turn in
  Eigen::Vector3d e2_ = Eigen::Vector3d::Zero();
  std::vector<double> radii_;
  double radiusStep_ = 0.0;
  std::vector<Node> nodes_;
  std::vector<float> cumulative_;  ///< normalised cumulative weights of nodes_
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
