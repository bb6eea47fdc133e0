/// @brief FruitBirthDeath: Metropolis–Hastings moves that start a fruit from several background parts at once, or
/// dissolve a whole fruit into the background (the sampled-shape chain's answer to single-site moves that open fruit
/// one part at a time).
#pragma once

#include "engine/core/random.h"
#include "engine/segmentation/gpis_component.h"
#include "engine/segmentation/new_fruit.h"
#include "engine/segmentation/part_observation_set.h"
#include "engine/segmentation/sampler.h"
#include "engine/segmentation/shape_prior.h"

#include <cstdint>
#include <memory>
#include <optional>
#include <unordered_map>
#include <vector>

namespace pomeseg::segmentation {

/// The parts by the place of their centroid, for the parts near a sphere. Immutable after construction.
class PartGrid {
 public:
  /// `cell`: the grid's cell edge; a query reaches at most this far from its centre.
  PartGrid(const PartObservationSet& parts, double cell);
  /// Parts whose centroid lies within `reach` (≤ the cell edge) of `centre`, ascending.
  void near(const Eigen::Vector3d& centre, double reach, std::vector<std::uint32_t>& out) const;

 private:
  const PartObservationSet& parts_;
  double cell_;
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> cells_;
};

/// What the moves need of the model: the CRP's weights and the background's density per observation.
struct BirthDeathModel {
  double concentration = 0.5;             ///< α
  double backgroundWeight = 1.0;          ///< β
  double backgroundPerObservation = 0.0;  ///< log density of one observation under the background
  double cutoff = 0.03;                   ///< a part farther than this from a sphere's surface is never proposed for it
};

/// The moves. A birth picks a background part a uniformly, draws a sphere s from a's one-part posterior (the
/// NewFruitTable's draw, density q_a(s) = p(Y_a | s) p(s) / p(Y_a)), and adds each other background part j within the
/// cutoff of s's surface (and with s's centre behind it) independently with probability π_j = p(Y_j | s) / (p(Y_j | s)
/// + p_bg(Y_j)), clamped to [0.001, 0.999]. A death picks a fruit uniformly and sends all its parts to the background.
/// Each is accepted by the Metropolis–Hastings ratio of the model's joint (the CRP with its background table, the
/// fruit's exact GP marginal given s, the sphere prior and its free-space factor), with the birth's proposal density
/// summed over every part of the fruit that could have been its anchor: the pair is reversible, so the chain keeps the
/// posterior (tested against full enumeration).
///
/// Threading: one per chain; not thread-safe (the table and the parts it reads are immutable and may be shared).
class FruitBirthDeath {
 public:
  FruitBirthDeath(const PartObservationSet& parts, const ShapePrior& prior, const GpisModel& model,
                  std::shared_ptr<const NewFruitTable> newFruit, const BirthDeathModel& weights);

  /// A born fruit: its parts (ascending), its sphere and its component (parts added, sphere set).
  struct Birth {
    std::vector<std::uint32_t> parts;
    std::unique_ptr<GpisComponent> component;
  };

  /// A birth from the state `assign` (per part: a fruit's slot, or −1 for the background) with `background` its
  /// background parts and `fruits` its fruit count. The fruit when accepted, nothing when not.
  [[nodiscard]] std::optional<Birth> tryBirth(const std::vector<std::int32_t>& assign,
                                              const std::vector<std::uint32_t>& background, int fruits, core::Rng& rng,
                                              BirthDeathMoves& moves) const;
  /// Whether the death of the fruit in slot `slot` (`fruit`, its component) is accepted, in the state `assign` with
  /// `backgroundCount` background parts and `fruits` fruits.
  [[nodiscard]] bool tryDeath(const std::vector<std::int32_t>& assign, std::int32_t slot, const GpisComponent& fruit,
                              int backgroundCount, int fruits, core::Rng& rng, BirthDeathMoves& moves) const;

 private:
  /// The parts a birth with sphere `sphere` may take, C(s): those where `inBackground` holds, within the cutoff of the
  /// surface and with the centre behind them (ascending), each with log π_j.
  struct Candidates {
    std::vector<std::uint32_t> parts;
    std::vector<double> logInclusion;
  };
  template <typename InBackground>
  [[nodiscard]] Candidates candidates(const Sphere& sphere, const InBackground& inBackground) const;
  /// log of the birth's proposal density for fruit `members` (ascending) with sphere `sphere`, from a state whose
  /// background (the fruit's parts included) holds `backgroundCount` parts and gives `candidates` for the sphere.
  [[nodiscard]] double logBirthProposal(const std::vector<std::uint32_t>& members, const Sphere& sphere,
                                        const Candidates& candidates, int backgroundCount) const;
  /// log π(with the fruit) − log π(its parts in the background), `backgroundCount` counted without the fruit.
  [[nodiscard]] double logJointGain(const GpisComponent& fruit, int backgroundCount) const;
  /// log q_a(s): the density of the anchor's one-part posterior at the sphere (−∞ where a draw cannot fall).
  [[nodiscard]] double logAnchorDensity(std::uint32_t anchor, const Sphere& sphere) const;
  [[nodiscard]] double logInclusion(std::uint32_t part, const Sphere& sphere) const;
  [[nodiscard]] double backgroundLogLikelihood(std::uint32_t part) const;

  const PartObservationSet& parts_;
  ShapePrior prior_;
  GpisModel model_;
  std::shared_ptr<const NewFruitTable> newFruit_;
  BirthDeathModel weights_;
  PartGrid grid_;
};

}  // namespace pomeseg::segmentation
