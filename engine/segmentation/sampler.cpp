#include "engine/segmentation/sampler.h"

#include "engine/core/error.h"
#include "engine/core/random.h"
#include "engine/segmentation/cell_key.h"
#include "engine/segmentation/fruit_birth_death.h"
#include "engine/segmentation/gpis_component.h"
#include "engine/segmentation/log_math.h"
#include "engine/segmentation/new_fruit.h"
#include "engine/segmentation/normal_likelihood.h"
#include "engine/segmentation/shape_prior.h"
#include "engine/segmentation/shape_sampler.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iterator>
#include <map>
#include <math.h>
#include <memory>
#include <mutex>
#include <numbers>
#include <thread>
#include <unordered_map>

namespace pomeseg::segmentation {
namespace {

const double kHalfLog2Pi = 0.5 * std::log(2.0 * std::numbers::pi);

}  // namespace

double priorPartLogLikelihood(const PartObservationSet& parts, std::uint32_t part, const Sphere& sphere,
                              const GpisModel& model) {
  const auto& obs = parts[part];
  Eigen::VectorXd e(static_cast<Eigen::Index>(obs.points.size()));
  for (std::size_t i = 0; i < obs.points.size(); ++i) {
    e[static_cast<Eigen::Index>(i)] = -sphere.signedDistance(obs.points[i]);
  }
  parts.ownFactor(part).triangularView<Eigen::Lower>().solveInPlace(e);
  return -0.5 * e.squaredNorm() - parts.ownHalfLogDet(part) - static_cast<double>(e.size()) * kHalfLog2Pi +
         normalLogRatio(obs, sphere, model.normalConcentration);
}

ShapePrior shapePriorFor(const PartObservationSet& parts, const SamplerConfig& config) {
  ShapePrior prior;
  prior.model = config.model;
  prior.centreVolume = config.centreVolume;
  prior.freeSpace = parts.freeSpace();
  if (prior.centreVolume <= 0.0) {
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e30);
    Eigen::Vector3d hi = Eigen::Vector3d::Constant(-1e30);
    for (const auto& p : parts.parts()) {
      lo = lo.cwiseMin(p.centroid);
      hi = hi.cwiseMax(p.centroid);
    }
    const Eigen::Vector3d extent = parts.size() == 0
                                       ? Eigen::Vector3d::Constant(2.0 * config.model.maxRadius)
                                       : Eigen::Vector3d((hi - lo).array() + 2.0 * config.model.maxRadius);
    prior.centreVolume = extent.prod();
  }
  return prior;
}

struct GibbsChain::Impl {
  const PartObservationSet& parts;
  const SamplerConfig config;  ///< a copy: a chain made from a temporary configuration must not dangle (found by ASan)
  core::Rng rng;
  ShapePrior prior;
  std::shared_ptr<const NewFruitTable> newFruit;
  ShapeMoves shapeMoves;
  std::unique_ptr<FruitBirthDeath> birthDeath;  ///< sampled shapes with fruit moves: whole-fruit births and deaths
  BirthDeathMoves fruitMoves;
  std::vector<std::unique_ptr<GpisComponent>> slots;  ///< null = free
  std::vector<std::size_t> freeSlots;
  std::vector<std::int32_t> assign;                                  ///< slot or −1
  std::unordered_map<std::uint64_t, std::vector<std::size_t>> grid;  ///< cell of sphere centre -> slots
  std::vector<std::uint64_t> cellOf;                                 ///< per slot
  double cell = 0.12;
  double bgPerObservation = 0.0;
  std::vector<double> newRadiusLogPrior;  ///< Refit: the four radii's prior weights
  bool naive = false;
  bool unculled = false;
  int sweepsDone = 0;

  /// Whether this sweep samples the spheres (Sampled, past the refitting start).
  [[nodiscard]] bool sampledNow() const {
    return config.shapes == ShapeInference::Sampled && sweepsDone >= config.refitStartSweeps;
  }

  Impl(const PartObservationSet& p, const SamplerConfig& c, std::uint64_t seed,
       std::shared_ptr<const NewFruitTable> table)
      : parts(p), config(c), rng(seed), prior(shapePriorFor(p, c)), newFruit(std::move(table)) {
    if (!newFruit && config.shapes == ShapeInference::Sampled) {
      newFruit = std::make_shared<const NewFruitTable>(parts, prior, 1);
    }
    double total = 0.0;
    for (const double r : config.newFruitRadii) {
      const double z = (r - config.model.radiusPrior) / config.model.radiusPriorSigma;
      newRadiusLogPrior.push_back(-0.5 * z * z);
      total += std::exp(-0.5 * z * z);
    }
    for (double& v : newRadiusLogPrior) {
      v -= std::log(total);
    }
    assign.assign(parts.size(), -1);
    const double s = std::hypot(config.model.signalSigma, config.model.noiseSigma);
    const double k = config.backgroundSigmaFactor;
    bgPerObservation = -0.5 * k * k - std::log(s) - kHalfLog2Pi;
    cell = config.model.maxRadius + config.candidateCutoff + 0.02;
    if (config.shapes == ShapeInference::Sampled && config.fruitMoves > 0) {
      BirthDeathModel weights;
      weights.concentration = config.concentration;
      weights.backgroundWeight = config.backgroundWeight;
      weights.backgroundPerObservation = bgPerObservation;
      weights.cutoff = config.candidateCutoff;
      birthDeath = std::make_unique<FruitBirthDeath>(parts, prior, config.model, newFruit, weights);
    }
  }

  void indexSlot(std::size_t slot) {
    if (cellOf.size() <= slot) {
      cellOf.resize(slot + 1, ~0ULL);
    }
    const std::uint64_t key = cellKey(slots[slot]->sphere().centre, cell);
    cellOf[slot] = key;
    grid[key].push_back(slot);
  }
  void unindexSlot(std::size_t slot) {
    auto& bucket = grid[cellOf[slot]];
    bucket.erase(std::remove(bucket.begin(), bucket.end(), slot), bucket.end());
    cellOf[slot] = ~0ULL;
  }
  void rebuildIndex() {
    grid.clear();
    for (std::size_t s = 0; s < slots.size(); ++s) {
      if (slots[s]) {
        indexSlot(s);
      }
    }
  }
  /// Components whose sphere surface is within the cutoff of the part's centroid.
  void candidates(std::uint32_t part, std::vector<std::size_t>& out) const {
    out.clear();
    if (naive || unculled) {
      for (std::size_t slot = 0; slot < slots.size(); ++slot) {
        if (slots[slot]) {
          out.push_back(slot);
        }
      }
      return;
    }
    const Eigen::Vector3d& c = parts[part].centroid;
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dz = -1; dz <= 1; ++dz) {
          const auto it = grid.find(cellKey(c, cell, Eigen::Vector3i(dx, dy, dz)));
          if (it == grid.end()) {
            continue;
          }
          for (const std::size_t slot : it->second) {
            if (std::abs(slots[slot]->sphere().signedDistance(c)) <= config.candidateCutoff) {
              out.push_back(slot);
            }
          }
        }
      }
    }
    std::sort(out.begin(), out.end());  // deterministic order whatever the hash map's
    out.erase(std::unique(out.begin(), out.end()), out.end());
  }
  [[nodiscard]] double backgroundLogLikelihood(std::uint32_t part) const {
    return bgPerObservation * static_cast<double>(parts[part].points.size());
  }
  std::size_t newSlot() {
    if (!freeSlots.empty()) {
      const std::size_t s = freeSlots.back();
      freeSlots.pop_back();
      slots[s] = std::make_unique<GpisComponent>(config.model, parts, naive);
      return s;
    }
    slots.push_back(std::make_unique<GpisComponent>(config.model, parts, naive));
    return slots.size() - 1;
  }
  /// Puts a ready component in a free slot; its index.
  std::size_t installSlot(std::unique_ptr<GpisComponent> component) {
    component->setNaiveReference(naive);
    if (!freeSlots.empty()) {
      const std::size_t slot = freeSlots.back();
      freeSlots.pop_back();
      slots[slot] = std::move(component);
      return slot;
    }
    slots.push_back(std::move(component));
    return slots.size() - 1;
  }
  /// config.fruitMoves whole-fruit moves, each a birth or a death with probability ½ (FruitBirthDeath). The slot
  /// index is stale afterwards: the caller rebuilds it.
  void birthDeathMoves(int& backgroundCount) {
    std::vector<std::uint32_t> background;
    for (std::uint32_t i = 0; i < assign.size(); ++i) {
      if (assign[i] < 0) {
        background.push_back(i);
      }
    }
    std::vector<std::size_t> live;
    for (std::size_t slot = 0; slot < slots.size(); ++slot) {
      if (slots[slot]) {
        live.push_back(slot);
      }
    }
    std::vector<std::uint32_t> merged;
    for (int move = 0; move < config.fruitMoves; ++move) {
      if (rng.uniform() < 0.5) {
        auto birth = birthDeath->tryBirth(assign, background, static_cast<int>(live.size()), rng, fruitMoves);
        if (!birth) {
          continue;
        }
        const std::size_t slot = installSlot(std::move(birth->component));
        for (const std::uint32_t part : birth->parts) {
          assign[part] = static_cast<std::int32_t>(slot);
        }
        backgroundCount -= static_cast<int>(birth->parts.size());
        merged.clear();
        std::set_difference(background.begin(), background.end(), birth->parts.begin(), birth->parts.end(),
                            std::back_inserter(merged));
        background.swap(merged);
        live.push_back(slot);
      } else if (!live.empty()) {
        const auto index = static_cast<std::size_t>(rng.integer(0, static_cast<std::int64_t>(live.size()) - 1));
        const std::size_t slot = live[index];
        if (!birthDeath->tryDeath(assign, static_cast<std::int32_t>(slot), *slots[slot], backgroundCount,
                                  static_cast<int>(live.size()), rng, fruitMoves)) {
          continue;
        }
        std::vector<std::uint32_t> freed = slots[slot]->parts();
        std::sort(freed.begin(), freed.end());
        for (const std::uint32_t part : freed) {
          assign[part] = -1;
        }
        backgroundCount += static_cast<int>(freed.size());
        merged.clear();
        std::merge(background.begin(), background.end(), freed.begin(), freed.end(), std::back_inserter(merged));
        background.swap(merged);
        slots[slot].reset();
        freeSlots.push_back(slot);
        live.erase(live.begin() + static_cast<std::ptrdiff_t>(index));
      }
    }
  }
};

GibbsChain::GibbsChain(const PartObservationSet& parts, const SamplerConfig& config, std::uint64_t seed,
                       std::shared_ptr<const NewFruitTable> newFruit)
    : impl_(std::make_unique<Impl>(parts, config, seed, std::move(newFruit))) {
  backgroundCount_ = static_cast<int>(parts.size());  // start with everything in the background
}

GibbsChain::~GibbsChain() = default;

void GibbsChain::setUnculled(bool unculled) {
  impl_->unculled = unculled;
}

void GibbsChain::setNaiveReference(bool naive) {
  impl_->naive = naive;
  for (auto& c : impl_->slots) {
    if (c) {
      c->setNaiveReference(naive);
    }
  }
}

bool GibbsChain::sweep(const std::stop_token& stop) {
  Impl& s = *impl_;
  const std::size_t n = s.parts.size();
  std::vector<std::uint32_t> order(n);
  for (std::size_t i = 0; i < n; ++i) {
    order[i] = static_cast<std::uint32_t>(i);
  }
  for (std::size_t i = n; i > 1; --i) {  // Fisher–Yates with the chain's own generator
    std::swap(order[i - 1], order[static_cast<std::size_t>(s.rng.integer(0, static_cast<std::int64_t>(i) - 1))]);
  }
  std::vector<std::size_t> candidates;
  std::vector<double> logWeights;
  std::vector<double> radiusTerms;
  for (const std::uint32_t part : order) {
    if (stop.stop_requested()) {
      return false;
    }
    // Take the part out of its component.
    const std::int32_t current = s.assign[part];
    if (current < 0) {
      --backgroundCount_;
    } else {
      const auto slot = static_cast<std::size_t>(current);
      s.slots[slot]->remove(part);
      if (s.slots[slot]->empty()) {
        s.unindexSlot(slot);
        s.slots[slot].reset();
        s.freeSlots.push_back(slot);
      }
    }
    // Score: every nearby fruit (weighted by its size), a new fruit (α), the background (n_bg + β).
    s.candidates(part, candidates);
    logWeights.clear();
    const bool sampled = s.sampledNow();
    const double normalKappa = s.config.model.normalConcentration;
    for (const std::size_t slot : candidates) {
      // Sampled shapes: a fruit whose centre is in front of the part cannot have produced it (its outside is seen).
      const bool possible = !sampled || centreBehind(s.parts[part], s.slots[slot]->sphere().centre);
      logWeights.push_back(possible ? std::log(static_cast<double>(s.slots[slot]->partCount())) +
                                          s.slots[slot]->predictiveLogLikelihood(part) +
                                          normalLogRatio(s.parts[part], s.slots[slot]->sphere(), normalKappa)
                                    : -INFINITY);
    }
    // A new fruit: α times the part's likelihood integrated over the sphere prior (NewFruitPredictive), or, refitting,
    // averaged over spheres tangent to the part at four radii.
    Sphere tangent;
    if (sampled) {
      logWeights.push_back(std::log(s.config.concentration) + (*s.newFruit)[part].logMarginal());
    } else {
      const auto& obs = s.parts[part];
      radiusTerms.clear();
      double bestNew = -INFINITY;
      for (std::size_t r = 0; r < s.config.newFruitRadii.size(); ++r) {
        const double radius = s.config.newFruitRadii[r];
        const Sphere sphere{obs.centroid - radius * obs.normal, radius};
        const double ll = s.newRadiusLogPrior[r] + priorPartLogLikelihood(s.parts, part, sphere, s.config.model);
        radiusTerms.push_back(ll);
        if (ll > bestNew) {
          bestNew = ll;
          tangent = sphere;
        }
      }
      logWeights.push_back(std::log(s.config.concentration) + logSumExp(radiusTerms));
    }
    logWeights.push_back(std::log(backgroundCount_ + s.config.backgroundWeight) + s.backgroundLogLikelihood(part));
    // Normalise in log space and draw.
    const double norm = logSumExp(logWeights);
    double u = s.rng.uniform();
    std::size_t choice = logWeights.size() - 1;
    for (std::size_t k = 0; k < logWeights.size(); ++k) {
      u -= std::exp(logWeights[k] - norm);
      if (u <= 0.0) {
        choice = k;
        break;
      }
    }
    if (choice < candidates.size()) {
      const std::size_t slot = candidates[choice];
      s.slots[slot]->add(part);
      s.assign[part] = static_cast<std::int32_t>(slot);
    } else if (choice == candidates.size()) {
      const std::size_t slot = s.newSlot();
      s.slots[slot]->add(part);
      s.slots[slot]->setSphere(sampled ? (*s.newFruit)[part].draw(s.rng) : tangent);  // sampled: the 1-part posterior
      s.indexSlot(slot);
      s.assign[part] = static_cast<std::int32_t>(slot);
    } else {
      s.assign[part] = -1;
      ++backgroundCount_;
    }
  }
  // Whole fruits born from the background or dissolved into it (sampled shapes).
  if (s.sampledNow() && s.birthDeath) {
    s.birthDeathMoves(backgroundCount_);
  }
  // The spheres given the assignment: Metropolis–Hastings moves on each (shape_sampler.h), then re-index.
  for (auto& c : s.slots) {
    if (!c) {
      continue;
    }
    if (s.sampledNow()) {
      sampleSphere(*c, s.prior, s.rng, s.config.shapeSteps, s.shapeMoves);
    } else {
      c->refitSphere();
    }
  }
  s.rebuildIndex();
  ++s.sweepsDone;
  return true;
}

void GibbsChain::setState(const std::vector<std::int32_t>& assignment, const std::vector<Sphere>& spheres) {
  Impl& s = *impl_;
  if (assignment.size() != s.parts.size()) {
    throw core::InputError("sampler state", "has " + std::to_string(assignment.size()) + " assignments for " +
                                                std::to_string(s.parts.size()) + " parts");
  }
  for (auto& c : s.slots) {
    c.reset();
  }
  s.slots.clear();
  s.freeSlots.clear();
  s.assign.assign(s.parts.size(), -1);
  std::map<std::int32_t, std::size_t> slotOf;
  backgroundCount_ = 0;
  for (std::uint32_t i = 0; i < s.parts.size(); ++i) {
    const std::int32_t label = assignment[i];
    if (label < 0 || static_cast<std::size_t>(label) >= spheres.size()) {
      ++backgroundCount_;
      continue;
    }
    auto [it, fresh] = slotOf.try_emplace(label, 0);
    if (fresh) {
      it->second = s.newSlot();
    }
    s.slots[it->second]->add(i);
    s.assign[i] = static_cast<std::int32_t>(it->second);
  }
  for (const auto& [label, slot] : slotOf) {
    s.slots[slot]->setSphere(spheres[static_cast<std::size_t>(label)]);
  }
  s.rebuildIndex();
}

std::pair<long long, long long> GibbsChain::shapeMoves() const {
  return {impl_->shapeMoves.proposed, impl_->shapeMoves.accepted};
}

const BirthDeathMoves& GibbsChain::fruitMoves() const {
  return impl_->fruitMoves;
}

int GibbsChain::componentCount() const {
  return static_cast<int>(
      std::count_if(impl_->slots.begin(), impl_->slots.end(), [](const auto& c) { return c != nullptr; }));
}

double GibbsChain::logJoint() const {
  const Impl& s = *impl_;
  const double alpha = s.config.concentration;
  const double beta = s.config.backgroundWeight;
  double lp = 0.0;
  int k = 0;
  for (const auto& c : s.slots) {
    if (!c) {
      continue;
    }
    ++k;
    lp += std::log(alpha) + logGamma(static_cast<double>(c->partCount()));  // CRP prior
    lp += c->marginalLogLikelihood() + c->normalLogLikelihood(c->sphere());
    if (s.sampledNow()) {
      lp += s.prior.logDensity(c->sphere()) + s.prior.logFreeSpace(c->sphere());
    } else {
      const double z = (c->sphere().radius - s.config.model.radiusPrior) / s.config.model.radiusPriorSigma;
      lp += -0.5 * z * z;
    }
  }
  lp += logGamma(backgroundCount_ + beta) - logGamma(beta);
  for (std::size_t i = 0; i < s.parts.size(); ++i) {
    if (s.assign[i] < 0) {
      lp += s.backgroundLogLikelihood(static_cast<std::uint32_t>(i));
    }
  }
  const double n = static_cast<double>(s.parts.size());
  lp -= logGamma(n + alpha + beta) - logGamma(alpha + beta);
  (void)k;
  return lp;
}

Sample GibbsChain::sample(int chain, int sweepIndex) const {
  const Impl& s = *impl_;
  Sample out;
  out.chain = chain;
  out.sweep = sweepIndex;
  out.logJoint = logJoint();
  out.assignment.assign(s.parts.size(), -1);
  std::map<std::int32_t, std::int32_t> label;  // slot -> label in order of first appearance by part
  for (std::size_t i = 0; i < s.parts.size(); ++i) {
    const std::int32_t slot = s.assign[i];
    if (slot < 0) {
      continue;
    }
    auto [it, inserted] = label.try_emplace(slot, static_cast<std::int32_t>(out.spheres.size()));
    if (inserted) {
      out.spheres.push_back(s.slots[static_cast<std::size_t>(slot)]->sphere());
      out.sizes.push_back(0);
    }
    out.assignment[i] = it->second;
    ++out.sizes[static_cast<std::size_t>(it->second)];
  }
  out.components = static_cast<int>(out.spheres.size());
  return out;
}

bool GibbsChain::consistent() const {
  const Impl& s = *impl_;
  std::vector<std::size_t> counts(s.slots.size(), 0);
  int bg = 0;
  for (const std::int32_t a : s.assign) {
    if (a < 0) {
      ++bg;
    } else if (static_cast<std::size_t>(a) >= s.slots.size() || !s.slots[static_cast<std::size_t>(a)]) {
      return false;
    } else {
      ++counts[static_cast<std::size_t>(a)];
    }
  }
  for (std::size_t k = 0; k < s.slots.size(); ++k) {
    if (s.slots[k] && (s.slots[k]->empty() || s.slots[k]->partCount() != counts[k])) {
      return false;
    }
  }
  return bg == backgroundCount_;
}

SamplerRun runSampler(const PartObservationSet& parts, const SamplerConfig& config, const SampleSink& sink,
                      const std::stop_token& stop, const std::vector<Sample>& starts) {
  const auto start = std::chrono::steady_clock::now();
  SamplerRun run;
  const int chains = std::max(1, config.chains);
  run.logJointTrace.resize(static_cast<std::size_t>(chains));
  run.componentTrace.resize(static_cast<std::size_t>(chains));
  std::vector<std::vector<Sample>> kept(static_cast<std::size_t>(chains));
  run.finalStates.resize(static_cast<std::size_t>(chains));
  std::vector<int> done(static_cast<std::size_t>(chains), 0);
  std::vector<double> sweepSeconds(static_cast<std::size_t>(chains), 0.0);
  std::vector<std::pair<long long, long long>> moves(static_cast<std::size_t>(chains), {0, 0});
  std::vector<BirthDeathMoves> fruitMoves(static_cast<std::size_t>(chains));
  const auto tableStart = std::chrono::steady_clock::now();
  const auto newFruit = config.shapes == ShapeInference::Sampled
                            ? std::make_shared<const NewFruitTable>(parts, shapePriorFor(parts, config), config.threads)
                            : nullptr;
  run.newFruitSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - tableStart).count();
  const auto runChain = [&](int c) {
    GibbsChain chain(parts, config, core::mix64(config.seed * 1000003ULL + static_cast<std::uint64_t>(c)), newFruit);
    if (!starts.empty()) {
      const Sample& initial = starts[static_cast<std::size_t>(c) % starts.size()];
      chain.setState(initial.assignment, initial.spheres);
    }
    const auto chainStart = std::chrono::steady_clock::now();
    for (int sweep = 0; sweep < config.sweeps; ++sweep) {
      if (!chain.sweep(stop)) {
        break;
      }
      done[static_cast<std::size_t>(c)] = sweep + 1;
      Sample sample = chain.sample(c, sweep);
      run.logJointTrace[static_cast<std::size_t>(c)].push_back(sample.logJoint);
      run.componentTrace[static_cast<std::size_t>(c)].push_back(sample.components);
      if (sink) {
        sink(sample);
      }
      if (sweep >= config.burnIn && (sweep - config.burnIn) % std::max(1, config.thin) == 0) {
        kept[static_cast<std::size_t>(c)].push_back(std::move(sample));
      }
    }
    moves[static_cast<std::size_t>(c)] = chain.shapeMoves();
    fruitMoves[static_cast<std::size_t>(c)] = chain.fruitMoves();
    run.finalStates[static_cast<std::size_t>(c)] = chain.sample(c, done[static_cast<std::size_t>(c)]);
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - chainStart).count();
    sweepSeconds[static_cast<std::size_t>(c)] =
        done[static_cast<std::size_t>(c)] > 0 ? elapsed / done[static_cast<std::size_t>(c)] : 0.0;
  };
  const int workers =
      std::min(chains, config.threads > 0 ? config.threads
                                          : static_cast<int>(std::max(1U, std::thread::hardware_concurrency())));
  {
    std::vector<std::jthread> pool;
    std::mutex next;
    int nextChain = 0;
    for (int w = 0; w < workers; ++w) {
      pool.emplace_back([&] {
        while (true) {
          int c = 0;
          {
            const std::lock_guard lock(next);
            if (nextChain >= chains) {
              return;
            }
            c = nextChain++;
          }
          runChain(c);
        }
      });
    }
  }
  for (auto& k : kept) {
    for (auto& s : k) {
      run.samples.push_back(std::move(s));
    }
  }
  run.sweepsDone = *std::min_element(done.begin(), done.end());
  run.stopped = stop.stop_requested() || run.sweepsDone < config.sweeps;
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  double total = 0.0;
  for (const double s : sweepSeconds) {
    total += s;
  }
  run.secondsPerSweep = total / chains;
  long long proposed = 0;
  long long accepted = 0;
  for (const auto& [p, a] : moves) {
    proposed += p;
    accepted += a;
  }
  for (const auto& m : fruitMoves) {
    run.fruitMoves += m;
  }
  run.shapeAcceptance = proposed > 0 ? static_cast<double>(accepted) / static_cast<double>(proposed) : 0.0;
  return run;
}

}  // namespace pomeseg::segmentation
