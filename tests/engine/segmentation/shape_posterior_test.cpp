// The sampler with the spheres in the posterior (ShapeInference::Sampled) against exact answers: a new fruit's prior
// predictive against importance sampling of the same integral, the sphere moves' long-run moments against the exact
// posterior, and the partition frequencies of a whole chain against full enumeration.
#include "engine/core/error.h"
#include "engine/segmentation/gpis_component.h"
#include "engine/segmentation/new_fruit.h"
#include "engine/segmentation/part_observations.h"
#include "engine/segmentation/sampler.h"
#include "engine/segmentation/segmentation.h"
#include "engine/segmentation/shape_prior.h"
#include "engine/segmentation/shape_sampler.h"
#include "engine/segmentation/synthetic_parts.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <iostream>
#include <map>
#include <numbers>

namespace pomeseg::segmentation {
namespace {

using Vector4 = Eigen::Vector4d;

/// The synthetic field of two touching apples; its observations.
struct TinyField {
  SyntheticField field;
  std::unique_ptr<PartObservationSet> observations;
  GpisModel model;

  TinyField() {
    SyntheticFieldOptions options;
    options.parts = 40;
    options.leafShare = 0.25;
    options.appleSpacing = 0.09;
    options.seed = 5;
    field = makeSyntheticField(options);
    observations = std::make_unique<PartObservationSet>(observationsFromParts(field.parts, field.viewpoint), model);
  }
  /// The first `count` parts of apple `apple`, nearest to its first part (a connected patch).
  [[nodiscard]] std::vector<std::uint32_t> partsOf(int apple, std::size_t count) const {
    std::vector<std::uint32_t> all;
    for (std::uint32_t i = 0; i < field.partApple.size(); ++i) {
      if (field.partApple[i] == apple) {
        all.push_back(i);
      }
    }
    const Eigen::Vector3d seed = (*observations)[all.front()].centroid;
    std::sort(all.begin(), all.end(), [&](std::uint32_t a, std::uint32_t b) {
      return ((*observations)[a].centroid - seed).norm() < ((*observations)[b].centroid - seed).norm();
    });
    all.resize(std::min(count, all.size()));
    return all;
  }
};

/// log ∫ p(Y_B | θ) p(θ) [centre behind every part] dθ and the posterior mean and sd of θ = (c, r), by importance
/// sampling from a defensive mixture (half a wide Gaussian around the fitted sphere, half uniform over a 10 cm box and
/// the radius bounds).
struct Importance {
  double logMarginal = 0.0;
  Vector4 mean = Vector4::Zero();
  Vector4 sd = Vector4::Zero();
  double relativeError = 0.0;  ///< of the marginal
};

Importance importance(const GpisComponent& component, const ShapePrior& prior, int samples, std::uint64_t seed) {
  core::Rng rng(seed);
  const auto points = component.points();
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : points) {
    mean += p;
  }
  mean /= static_cast<double>(points.size());
  const Eigen::Vector3d n = component.normalSum().normalized();
  const Sphere fit = fitSphere(points, component.normalSum(), prior.model, {mean - prior.model.radiusPrior * n, 0.04});
  const Vector4 mu(fit.centre.x(), fit.centre.y(), fit.centre.z(), fit.radius);
  const Vector4 sigma(0.012, 0.012, 0.012, 0.008);
  const double half = 0.05;
  const double lo = prior.model.minRadius;
  const double hi = prior.model.maxRadius;
  const double logUniform = -std::log(std::pow(2 * half, 3) * (hi - lo));
  std::vector<double> logW;
  std::vector<Vector4> thetas;
  for (int s = 0; s < samples; ++s) {
    Vector4 t;
    if (rng.uniform() < 0.5) {
      for (int k = 0; k < 4; ++k) {
        t[k] = mu[k] + sigma[k] * rng.normal();
      }
    } else {
      for (int k = 0; k < 3; ++k) {
        t[k] = mu[k] + (2 * rng.uniform() - 1) * half;
      }
      t[3] = lo + rng.uniform() * (hi - lo);
    }
    double logGauss = 0.0;
    for (int k = 0; k < 4; ++k) {
      const double z = (t[k] - mu[k]) / sigma[k];
      logGauss += -0.5 * z * z - std::log(sigma[k] * std::sqrt(2 * std::numbers::pi));
    }
    const bool inBox = (t.head<3>() - mu.head<3>()).cwiseAbs().maxCoeff() <= half && t[3] >= lo && t[3] <= hi;
    const double q = std::log(0.5 * std::exp(logGauss) + (inBox ? 0.5 * std::exp(logUniform) : 0.0));
    const Sphere sphere{t.head<3>(), t[3]};
    const double logR = prior.logRadius(t[3]);
    if (!std::isfinite(logR) || !component.centreBehindEveryPart(sphere.centre)) {
      continue;
    }
    logW.push_back(component.marginalLogLikelihoodAt(sphere) + component.normalLogLikelihood(sphere) + logR +
                   prior.logCentre() - q);
    thetas.push_back(t);
  }
  const double top = *std::max_element(logW.begin(), logW.end());
  double sum = 0.0;
  double sum2 = 0.0;
  Vector4 m = Vector4::Zero();
  Vector4 m2 = Vector4::Zero();
  for (std::size_t i = 0; i < logW.size(); ++i) {
    const double w = std::exp(logW[i] - top);
    sum += w;
    sum2 += w * w;
    m += w * thetas[i];
    m2 += w * thetas[i].cwiseAbs2();
  }
  Importance out;
  out.logMarginal = top + std::log(sum / samples);
  out.mean = m / sum;
  out.sd = (m2 / sum - out.mean.cwiseAbs2()).cwiseMax(0.0).cwiseSqrt();
  const double meanW = sum / samples;
  const double varW = sum2 / samples - meanW * meanW;
  out.relativeError = std::sqrt(varW / samples) / meanW;
  return out;
}

ShapePrior priorOf(const GpisModel& model, double volume) {
  ShapePrior prior;
  prior.model = model;
  prior.centreVolume = volume;
  return prior;
}

TEST(NewFruitPredictive, MatchesImportanceSamplingOfTheSameIntegral) {
  const TinyField f;
  const ShapePrior prior = priorOf(f.model, 0.01);
  int checked = 0;
  for (std::uint32_t part = 0; part < f.observations->size() && checked < 6; part += 5) {
    const NewFruitPredictive quadrature(*f.observations, part, prior);
    GpisComponent one(f.model, *f.observations);
    one.add(part);
    const Importance is = importance(one, prior, 400000, 11 + part);
    std::cout << "[ measured ] part " << part << ": quadrature " << quadrature.logMarginal() << ", importance "
              << is.logMarginal << " (relative error " << is.relativeError << ")\n";
    EXPECT_NEAR(quadrature.logMarginal(), is.logMarginal, 0.05 + 3 * is.relativeError) << "part " << part;
    ++checked;
  }
}

TEST(SampleSphere, LongRunMomentsMatchTheExactPosterior) {
  const TinyField f;
  const ShapePrior prior = priorOf(f.model, 0.01);
  for (const std::size_t count : {1U, 3U}) {
    GpisComponent component(f.model, *f.observations);
    for (const std::uint32_t part : f.partsOf(0, count)) {
      component.add(part);
    }
    Importance exact = importance(component, prior, 400000, 5 + count);
    Vector4 exactSe = exact.sd / std::sqrt(400000.0 / 10.0);  // importance: a tenth of the draws effective, at worst
    if (count == 1) {
      // One patch leaves the centre free over much of the hemisphere behind it: the quadrature's own exact draws
      // (NewFruitPredictive) are the better reference there.
      const NewFruitPredictive quadrature(*f.observations, f.partsOf(0, 1).front(), prior);
      core::Rng draws(3);
      Vector4 m = Vector4::Zero();
      Vector4 m2 = Vector4::Zero();
      const int count1 = 100000;
      for (int i = 0; i < count1; ++i) {
        const Sphere d = quadrature.draw(draws);
        const Vector4 t(d.centre.x(), d.centre.y(), d.centre.z(), d.radius);
        m += t / count1;
        m2 += t.cwiseAbs2() / count1;
      }
      exact.mean = m;
      exact.sd = (m2 - m.cwiseAbs2()).cwiseMax(0.0).cwiseSqrt();
      exactSe = exact.sd / std::sqrt(static_cast<double>(count1));
    }
    core::Rng rng(17 + count);
    ShapeMoves moves;
    const int sweeps = 20000;
    const int batches = 40;
    std::vector<Vector4> batchMeans(batches, Vector4::Zero());
    Vector4 sum = Vector4::Zero();
    for (int i = 0; i < 500; ++i) {  // burn-in from the tangent start
      sampleSphere(component, prior, rng, 2, moves);
    }
    for (int i = 0; i < sweeps; ++i) {
      sampleSphere(component, prior, rng, 2, moves);
      const Sphere& s = component.sphere();
      const Vector4 t(s.centre.x(), s.centre.y(), s.centre.z(), s.radius);
      sum += t;
      batchMeans[static_cast<std::size_t>(i / (sweeps / batches))] += t / (sweeps / batches);
    }
    const Vector4 mean = sum / sweeps;
    Vector4 se = Vector4::Zero();  // batch-means standard error of the chain's mean
    for (const auto& b : batchMeans) {
      se += (b - mean).cwiseAbs2();
    }
    se = (se / (batches - 1) / batches).cwiseSqrt();
    std::cout << "[ measured ] " << count << " part(s): acceptance "
              << static_cast<double>(moves.accepted) / static_cast<double>(moves.proposed) << "; radius mean "
              << mean[3] * 1000 << " mm (exact " << exact.mean[3] * 1000 << " ± sd " << exact.sd[3] * 1000
              << "), chain s.e. " << se[3] * 1000 << " mm\n";
    for (int k = 0; k < 4; ++k) {
      // Within 4 standard errors of the chain and of the reference, plus 3 % of a posterior sd (the quadrature's grid).
      EXPECT_NEAR(mean[k], exact.mean[k], 4.0 * (se[k] + exactSe[k]) + 0.03 * exact.sd[k])
          << "component " << k << ", " << count << " part(s): exact sd " << exact.sd[k] << ", chain s.e. " << se[k];
    }
  }
}

/// Every state of a few parts: each part in the background or in one block of a partition of the rest.
void enumerate(std::size_t n, std::size_t i, std::vector<std::int32_t>& labels, int blocks,
               std::vector<std::vector<std::int32_t>>& out) {
  if (i == n) {
    out.push_back(labels);
    return;
  }
  for (int b = -1; b <= blocks; ++b) {
    labels[i] = b;
    enumerate(n, i + 1, labels, std::max(blocks, b == blocks ? blocks + 1 : blocks), out);
  }
}

TEST(GibbsChain, PartitionFrequenciesMatchFullEnumerationWithAndWithoutFruitMoves) {
  // Four parts: three of one apple (adjacent), one of the other. The exact posterior of every state from the
  // model's joint (the CRP with a background table, blocks' spheres integrated by importance sampling), then the
  // chain's long-run frequencies against it by a chi-square test at the 0.1 % level (fixed seeds).
  const TinyField f;
  std::vector<std::uint32_t> chosen = f.partsOf(0, 3);
  chosen.push_back(f.partsOf(1, 1).front());
  std::vector<PartObservation> four;
  for (const std::uint32_t p : chosen) {
    four.push_back((*f.observations)[p]);
  }
  // Without the normals' factor (κ = 0, with and without the whole-fruit moves), then with it (κ = 3, with the moves):
  // the factor enters every score, the new-fruit table, the sphere moves and the births' joint, and the exact
  // posterior below includes it through the blocks' marginals.
  for (const double kappa : {0.0, 3.0}) {
    SamplerConfig config;
    config.shapes = ShapeInference::Sampled;
    config.centreVolume = 0.01;
    config.concentration = 1.0;
    // A background that competes, so that several states carry weight (the normals' factor favours the fruit).
    config.backgroundSigmaFactor = kappa > 0.0 ? 1.0 : 1.6;
    config.model.normalConcentration = kappa;
    const PartObservationSet parts(four, config.model);
    const ShapePrior prior = shapePriorFor(parts, config);
    const std::size_t n = parts.size();
    std::vector<std::vector<std::int32_t>> states;
    std::vector<std::int32_t> labels(n, -1);
    enumerate(n, 0, labels, 0, states);
    ASSERT_EQ(states.size(), 52U);
    const double s = std::hypot(config.model.signalSigma, config.model.noiseSigma);
    const double bgPerObservation = -0.5 * config.backgroundSigmaFactor * config.backgroundSigmaFactor - std::log(s) -
                                    0.5 * std::log(2.0 * std::numbers::pi);
    std::map<unsigned, double> blockLog;  // subset bitmask -> log M(B)
    const auto blockMarginal = [&](unsigned mask) {
      if (const auto it = blockLog.find(mask); it != blockLog.end()) {
        return it->second;
      }
      GpisComponent c(config.model, parts);
      for (std::uint32_t i = 0; i < n; ++i) {
        if ((mask >> i) & 1U) {
          c.add(i);
        }
      }
      const double v = importance(c, prior, 300000, 1000 + mask).logMarginal;
      blockLog[mask] = v;
      return v;
    };
    const double alpha = config.concentration;
    const double beta = config.backgroundWeight;
    std::vector<double> logP;
    for (const auto& st : states) {
      int background = 0;
      double lp = 0.0;
      std::map<int, unsigned> masks;
      for (std::uint32_t i = 0; i < n; ++i) {
        if (st[i] < 0) {
          ++background;
          lp += bgPerObservation * static_cast<double>(parts[i].points.size());
        } else {
          masks[st[i]] |= 1U << i;
        }
      }
      lp += std::lgamma(background + beta) - std::lgamma(beta);
      for (const auto& [label, mask] : masks) {
        lp += std::log(alpha) + std::lgamma(static_cast<double>(std::popcount(mask))) + blockMarginal(mask);
      }
      logP.push_back(lp);
    }
    const double top = *std::max_element(logP.begin(), logP.end());
    double z = 0.0;
    for (const double v : logP) {
      z += std::exp(v - top);
    }
    std::map<std::vector<std::int32_t>, double> exact;
    for (std::size_t k = 0; k < states.size(); ++k) {
      exact[states[k]] = std::exp(logP[k] - top) / z;
    }
    // The chains: 4 of 30 000 sweeps, every 10th kept after 200; with the single-site moves alone, then with three
    // whole-fruit births or deaths per sweep as well (their proposal must keep the same posterior).
    for (const int fruitMoves : kappa > 0.0 ? std::vector<int>{3} : std::vector<int>{0, 3}) {
      SCOPED_TRACE("normal κ " + std::to_string(kappa) + ", fruit moves per sweep: " + std::to_string(fruitMoves));
      config.fruitMoves = fruitMoves;
      std::map<std::vector<std::int32_t>, double> counts;
      double kept = 0.0;
      BirthDeathMoves moves;
      for (std::uint64_t chainSeed = 1; chainSeed <= 4; ++chainSeed) {
        GibbsChain chain(parts, config, 900 + chainSeed);
        for (int sweep = 0; sweep < 30000; ++sweep) {
          ASSERT_TRUE(chain.sweep());
          if (sweep >= 200 && sweep % 10 == 0) {
            counts[chain.sample(0, sweep).assignment] += 1.0;
            kept += 1.0;
          }
        }
        moves += chain.fruitMoves();
      }
      if (fruitMoves > 0) {
        EXPECT_GT(moves.birthsAccepted, 100) << moves.births << " births proposed";
        EXPECT_GT(moves.deathsAccepted, 100) << moves.deaths << " deaths proposed";
        std::cout << "[ measured ] whole-fruit moves: " << moves.birthsAccepted << " of " << moves.births
                  << " births and " << moves.deathsAccepted << " of " << moves.deaths << " deaths accepted\n";
      }
      // Chi-square over the states expected at least 10 times (the rest pooled).
      double chi2 = 0.0;
      int dof = -1;
      double pooledExpected = 0.0;
      double pooledSeen = 0.0;
      double largest = 0.0;
      for (const auto& [state, p] : exact) {
        const double expected = p * kept;
        const double seen = counts.count(state) ? counts[state] : 0.0;
        largest = std::max(largest, p);
        if (expected >= 10.0) {
          chi2 += (seen - expected) * (seen - expected) / expected;
          ++dof;
        } else {
          pooledExpected += expected;
          pooledSeen += seen;
        }
      }
      if (pooledExpected >= 10.0) {
        chi2 += (pooledSeen - pooledExpected) * (pooledSeen - pooledExpected) / pooledExpected;
        ++dof;
      }
      ASSERT_GE(dof, 4) << "the test needs several states with weight";
      EXPECT_LT(largest, 0.9);
      // The 0.1 % critical value of chi-square (Wilson–Hilferty).
      const double zq = 3.090;
      const double k = dof;
      const double critical = k * std::pow(1.0 - 2.0 / (9.0 * k) + zq * std::sqrt(2.0 / (9.0 * k)), 3);
      std::cout << "[ measured ] κ " << kappa << ": " << kept << " kept states over " << dof + 1
                << " cells: chi-square " << chi2 << " (0.1 % "
                << "critical " << critical << "); the likeliest state has p = " << largest << "\n";
      EXPECT_LT(chi2, critical);
    }
  }
}

TEST(GibbsChain, FruitMovesOpenTheApplesOfALargeFieldThatSingleSiteMovesOpenOnePartAtATime) {
  // From the all-background start the proper new-fruit predictive opens a fruit one part at a time; births of
  // several parts at once find a 1000-part field's apples within a few sweeps.
  SyntheticFieldOptions options;
  options.parts = 1000;
  options.seed = 11;
  const SyntheticField field = makeSyntheticField(options);
  SamplerConfig config;
  config.shapes = ShapeInference::Sampled;
  const PartObservationSet parts(observationsFromParts(field.parts, field.viewpoint), config.model);
  std::map<int, double> share;
  for (const int fruitMoves : {0, 10}) {
    config.fruitMoves = fruitMoves;
    GibbsChain chain(parts, config, 21);
    for (int sweep = 0; sweep < 10; ++sweep) {
      ASSERT_TRUE(chain.sweep());
    }
    ASSERT_TRUE(chain.consistent());
    share[fruitMoves] = appleAccuracy(chain.sample(0, 10).assignment, field.partApple);
    const BirthDeathMoves& moves = chain.fruitMoves();
    std::cout << "[ measured ] " << fruitMoves << " fruit moves per sweep: " << 100.0 * share[fruitMoves]
              << " % of apple parts in their apple's fruit after 10 sweeps (" << chain.componentCount()
              << " fruits; births " << moves.birthsAccepted << " / " << moves.births << ", deaths "
              << moves.deathsAccepted << " / " << moves.deaths << ")\n";
  }
  EXPECT_GT(share[10], share[0] + 0.03);
}

TEST(SegmentParts, SampledShapesGiveIntervalsThatHoldTheTruthWhereRefittingGivesPoints) {
  const TinyField f;
  SegmentationConfig config;
  config.sampler.sweeps = 80;
  config.sampler.burnIn = 20;
  config.surfaces = false;
  double refitWidth = 0.0;
  for (const ShapeInference mode : {ShapeInference::Refit, ShapeInference::Sampled}) {
    config.sampler.shapes = mode;
    const SegmentationResult r =
        segmentParts(f.field.parts, f.field.map, SensorViewpoints{f.field.viewpoint, {}}, config);
    ASSERT_EQ(r.apples.size(), 2U) << shapeInferenceName(mode);
    for (const Sphere& truth : f.field.apples) {
      const auto a = std::min_element(r.apples.begin(), r.apples.end(), [&](const auto& x, const auto& y) {
        return (x.centre - truth.centre).norm() < (y.centre - truth.centre).norm();
      });
      const double width = a->radiusHigh - a->radiusLow;
      std::cout << "[ measured ] " << shapeInferenceName(mode) << ": true radius " << truth.radius * 1000
                << " mm, 90 % interval " << a->radiusLow * 1000 << "–" << a->radiusHigh * 1000 << " mm\n";
      if (mode == ShapeInference::Refit) {
        refitWidth = std::max(refitWidth, width);
      } else {
        EXPECT_GE(truth.radius, a->radiusLow);
        EXPECT_LE(truth.radius, a->radiusHigh);
        EXPECT_GT(width, 0.002) << "a one-sided view leaves millimetres of doubt";
        EXPECT_LE(a->radiusQ25, a->radius);
        EXPECT_GE(a->radiusQ75, a->radius);
        EXPECT_LE(a->radiusLow, a->radiusQ25);
        EXPECT_GE(a->radiusHigh, a->radiusQ75);
        for (int axis = 0; axis < 3; ++axis) {
          EXPECT_LE(a->centreLow[axis], a->centreHigh[axis]);
        }
      }
    }
    if (mode == ShapeInference::Sampled) {
      EXPECT_GT(r.run.shapeAcceptance, 0.1);
      EXPECT_GT(r.run.newFruitSeconds, 0.0);
    }
  }
  EXPECT_LT(refitWidth, 0.002) << "refitting: the interval measures only how the assignments vary";
}

TEST(SegmentationConfig, ShapeSettingsRoundTripAndBadOnesAreNamed) {
  SegmentationConfig c;
  c.sampler.shapes = ShapeInference::Sampled;
  c.sampler.refitStartSweeps = 20;
  c.sampler.centreVolume = 0.5;
  c.sampler.fruitMoves = 7;
  const SegmentationConfig back = segmentationConfigFromJson(segmentationConfigToJson(c), "config.json");
  EXPECT_EQ(back.sampler.shapes, ShapeInference::Sampled);
  EXPECT_EQ(back.sampler.refitStartSweeps, 20);
  EXPECT_DOUBLE_EQ(back.sampler.centreVolume, 0.5);
  EXPECT_EQ(back.sampler.fruitMoves, 7);
  for (const auto& [json, part] : std::vector<std::pair<std::string, std::string>>{
           {R"({"shapes": "exact"})", "shapes"},
           {R"({"shapes": "sampled", "refit_start_sweeps": 500})", "refit_start_sweeps"},
           {R"({"centre_volume_m3": -1})", "centre_volume_m3"},
           {R"({"shape_steps": 1000})", "shape_steps"},
           {R"({"fruit_moves": -1})", "fruit_moves"}}) {
    try {
      (void)segmentationConfigFromJson(nlohmann::json::parse(json), "config.json");
      ADD_FAILURE() << "accepted " << json;
    } catch (const core::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace pomeseg::segmentation
