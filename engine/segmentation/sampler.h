/// @brief The collapsed Gibbs sampler of the Dirichlet-process mixture of GPIS (paper Eqs. 1–2).
#pragma once

#include "engine/segmentation/gpis_model.h"
#include "engine/segmentation/part_observation_set.h"

#include <cstdint>
#include <functional>
#include <memory>
#include <stop_token>
#include <vector>

namespace pomeseg::segmentation {

/// How each fruit's sphere is treated.
/// - Refit: re-fitted to its parts (MAP with the radius prior) after every sweep, a new fruit scored with spheres
///   tangent to the part at four radii — the sampler as it was; intervals measure only how the assignments vary.
/// - Sampled: the sphere is part of the posterior — Metropolis–Hastings moves on the exact GP marginal with the
///   ShapePrior, a new fruit scored by its prior predictive (NewFruitPredictive) and its sphere drawn from it.
enum class ShapeInference { Refit, Sampled };
[[nodiscard]] const char* shapeInferenceName(ShapeInference mode);

struct SamplerConfig {
  GpisModel model;
  double concentration = 0.5;     ///< α of the Chinese restaurant process (weight of a new fruit)
  double backgroundWeight = 1.0;  ///< β: pseudo-count of the background (noise) component
  /// The background's density per observation is N(κ s; 0, s), s² = σ_f² + σ_n²: a part whose
  /// points sit further than about κ s from every sphere is likelier noise than fruit.
  double backgroundSigmaFactor = 2.5;
  int sweeps = 120;
  int burnIn = 40;  ///< sweeps discarded before samples are kept
  int thin = 1;     ///< keep every thin-th sweep after burn-in
  int chains = 2;
  int threads = 0;  ///< chains run in parallel on up to this many threads (0 = all cores)
  std::uint64_t seed = 1;
  /// Components whose sphere is further than this beyond its surface from a part are not scored
  /// for it: their weight is below e⁻⁷⁰ of the alternatives (exact to double precision).
  double candidateCutoff = 0.03;
  /// m³ of the region a fruit's centre is uniformly likely in (the position prior); 0 = the box around every part's
  /// centroid grown by the largest radius on each side (the space the scan saw).
  double centreVolume = 0.0;
  ShapeInference shapes = ShapeInference::Refit;
  std::vector<double> newFruitRadii{0.033, 0.038, 0.043, 0.048};  ///< Refit: a new fruit's radii, averaged
  /// Random-walk Metropolis steps on each fruit's sphere per sweep (after one independence proposal).
  int shapeSteps = 2;
  /// Sampled shapes: the first this many sweeps of every chain refit instead (a starting point only: they fall in
  /// the burn-in, which must be longer): the proper new-fruit predictive starts fruit slowly from an all-background
  /// state, the refitting sweeps find the fruit quickly, then the chain samples the sampled-shape posterior.
  int refitStartSweeps = 0;
  /// Sampled shapes: Metropolis–Hastings moves per sweep that start a fruit from several background parts at once or
  /// dissolve a whole fruit (FruitBirthDeath), after the sweep over the parts; 0 = single-site moves only.
  int fruitMoves = 10;
};

/// Whole-fruit moves (FruitBirthDeath) proposed and accepted, per kind.
struct BirthDeathMoves {
  long long births = 0;
  long long birthsAccepted = 0;
  long long deaths = 0;
  long long deathsAccepted = 0;
  BirthDeathMoves& operator+=(const BirthDeathMoves& other) {
    births += other.births;
    birthsAccepted += other.birthsAccepted;
    deaths += other.deaths;
    deathsAccepted += other.deathsAccepted;
    return *this;
  }
};

class NewFruitTable;
struct ShapePrior;

/// The shape prior of a run: the model's radius prior and the position prior's volume (config.centreVolume, or the
/// box the parts span grown by the largest radius).
[[nodiscard]] ShapePrior shapePriorFor(const PartObservationSet& parts, const SamplerConfig& config);

/// One state of a chain. `assignment[i]` is the component label of part i (0, 1, … in order of
/// first appearance), or −1 for background; `spheres[label]` is that component's sphere.
struct Sample {
  int chain = 0;
  int sweep = 0;
  int components = 0;
  double logJoint = 0.0;
  std::vector<std::int32_t> assignment;
  std::vector<Sphere> spheres;
  std::vector<std::int32_t> sizes;  ///< parts per label
};

/// Called for every sweep of every chain, from the chain's thread: must be thread-safe and quick.
using SampleSink = std::function<void(const Sample&)>;

struct SamplerRun {
  std::vector<Sample> samples;                     ///< kept samples of all chains (after burn-in, thinned)
  std::vector<std::vector<double>> logJointTrace;  ///< per chain, per sweep
  std::vector<std::vector<int>> componentTrace;    ///< per chain, per sweep
  int sweepsDone = 0;                              ///< per chain (fewer than config.sweeps when stopped)
  double seconds = 0.0;
  double secondsPerSweep = 0.0;     ///< mean over chains
  double newFruitSeconds = 0.0;     ///< the new-fruit table (once, shared by the chains)
  std::vector<Sample> finalStates;  ///< each chain's last state (where a streaming posterior continues from)
  double shapeAcceptance = 0.0;     ///< accepted / proposed sphere moves over all chains
  BirthDeathMoves fruitMoves;       ///< whole-fruit moves over all chains
  bool stopped = false;
};

/// Runs the chains. A stop request ends every chain within the current sweep; the samples kept
/// so far are returned (stopped = true). Same config and seed give the same samples, whatever
/// the thread count.
/// `starts`, when not empty: chain c starts from starts[c % starts.size()] (GibbsChain::setState).
[[nodiscard]] SamplerRun runSampler(const PartObservationSet& parts, const SamplerConfig& config,
                                    const SampleSink& sink = {}, const std::stop_token& stop = {},
                                    const std::vector<Sample>& starts = {});

/// One chain, exposed for tests and benchmarks.
class GibbsChain {
 public:
  /// `newFruit`: every part's prior predictive as a new fruit (computed here when not given; runSampler shares one).
  /// `parts` must outlive the chain; `config` is copied.
  GibbsChain(const PartObservationSet& parts, const SamplerConfig& config, std::uint64_t seed,
             std::shared_ptr<const NewFruitTable> newFruit = nullptr);
  ~GibbsChain();
  GibbsChain(const GibbsChain&) = delete;
  GibbsChain& operator=(const GibbsChain&) = delete;

  /// Starts the chain from a state instead of everything in the background (a streaming posterior continues from the
  /// previous view's): `assignment[i]` a label or −1, `spheres[label]` that fruit's sphere. Labels without parts are
  /// dropped; throws core::InputError when the sizes do not match the parts.
  void setState(const std::vector<std::int32_t>& assignment, const std::vector<Sphere>& spheres);
  /// One sweep over all parts in random order; false if stopped midway.
  bool sweep(const std::stop_token& stop = {});
  [[nodiscard]] Sample sample(int chain, int sweepIndex) const;
  [[nodiscard]] double logJoint() const;
  [[nodiscard]] int componentCount() const;
  [[nodiscard]] int backgroundCount() const { return backgroundCount_; }
  /// Metropolis–Hastings moves on the spheres so far: proposed and accepted.
  [[nodiscard]] std::pair<long long, long long> shapeMoves() const;
  /// Whole-fruit birth and death moves so far (sampled shapes).
  [[nodiscard]] const BirthDeathMoves& fruitMoves() const;
  /// Benchmarks and tests: score every component by refactoring its covariance from scratch (the
  /// textbook sampler), instead of trial block appends against the nearby components only.
  void setNaiveReference(bool naive);
  /// Benchmarks: score every component for every part (no spatial culling), with the incremental algebra kept — the
  /// fair reference for the culling's share of the speed-up.
  void setUnculled(bool unculled);
  /// Consistency check for tests: sizes match assignments, no empty components.
  [[nodiscard]] bool consistent() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int backgroundCount_ = 0;
};

/// log p(Y_s) of part s under the prior GP with sphere `sphere` (no other data), with its normal's factor under
/// `model`'s κ (normal_likelihood.h; the set's covariances are `model`'s too).
[[nodiscard]] double priorPartLogLikelihood(const PartObservationSet& parts, std::uint32_t part, const Sphere& sphere,
                                            const GpisModel& model);

}  // namespace pomeseg::segmentation
