// Geweke's joint-distribution test of the sphere moves (Geweke 2004, "Getting it right"): alternate drawing the data
// from the model given the sphere, y ~ N(m_θ(X), K + σ_n² I), and moving the sphere with the sampler's kernel given
// that data (sampleSphere). If the kernel leaves p(θ | y) invariant, the sphere's long-run distribution is its prior;
// a kernel that does not (the old MAP re-fit) drifts away from it.
#include "engine/core/random.h"
#include "engine/segmentation/gpis_component.h"
#include "engine/segmentation/part_observation_set.h"
#include "engine/segmentation/shape_prior.h"
#include "engine/segmentation/shape_sampler.h"

#include <Eigen/Cholesky>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <iostream>
#include <numbers>
#include <string>
#include <vector>

namespace pomeseg::segmentation {
namespace {

constexpr double kHalfSide = 0.015;  ///< m: the centre prior is uniform over a 3 cm cube around the origin

/// Three parts of four points each on the top cap of a 40 mm sphere about the origin, normals outward: every centre
/// in the prior's cube lies behind all of them, so the prior is exactly "uniform over the cube".
std::vector<PartObservation> capParts() {
  std::vector<PartObservation> parts;
  const std::vector<Eigen::Vector3d> directions{Eigen::Vector3d(0.0, 0.0, 1.0),
                                                Eigen::Vector3d(0.5, 0.0, 0.87).normalized(),
                                                Eigen::Vector3d(-0.25, 0.45, 0.86).normalized()};
  for (std::size_t i = 0; i < directions.size(); ++i) {
    PartObservation part;
    part.part = static_cast<std::uint32_t>(i);
    part.normal = directions[i];
    part.centroid = 0.04 * directions[i];
    const Eigen::Vector3d u = directions[i].unitOrthogonal();
    const Eigen::Vector3d v = directions[i].cross(u);
    for (const auto& [a, b] : {std::pair{0.0, 0.0}, {0.008, 0.0}, {-0.004, 0.007}, {-0.004, -0.007}}) {
      part.points.push_back(0.04 * (directions[i] + (a * u + b * v) / 0.04).normalized());
    }
    parts.push_back(std::move(part));
  }
  return parts;
}

struct Moments {
  std::vector<double> mean;
  std::vector<double> standardError;  ///< batch means
};

/// Long-run means of `functions` of the sphere over the successive-conditional chain, with batch-means errors.
Moments successiveConditional(const std::function<void(GpisComponent&, const ShapePrior&, core::Rng&)>& move,
                              const std::vector<std::function<double(const Sphere&)>>& functions, int iterations,
                              std::uint64_t seed) {
  const GpisModel model;
  ShapePrior prior;
  prior.model = model;
  prior.centreVolume = std::pow(2.0 * kHalfSide, 3);
  prior.centreRegion = Eigen::AlignedBox3d(Eigen::Vector3d::Constant(-kHalfSide), Eigen::Vector3d::Constant(kHalfSide));
  std::vector<PartObservation> parts = capParts();
  std::vector<Eigen::Vector3d> x;
  for (const auto& p : parts) {
    x.insert(x.end(), p.points.begin(), p.points.end());
  }
  const Eigen::MatrixXd l = Eigen::LLT<Eigen::MatrixXd>(model.covarianceWithNoise(x)).matrixL();
  core::Rng rng(seed);
  Sphere theta{Eigen::Vector3d::Zero(), model.radiusPrior};
  const int batches = 50;
  const int perBatch = iterations / batches;
  std::vector<std::vector<double>> batchMeans(functions.size(), std::vector<double>(batches, 0.0));
  for (int it = 0; it < batches * perBatch; ++it) {
    // The data given the sphere, from the model: the sphere's signed distance plus the GP and the noise.
    Eigen::VectorXd z(static_cast<Eigen::Index>(x.size()));
    for (Eigen::Index i = 0; i < z.size(); ++i) {
      z[i] = rng.normal();
    }
    const Eigen::VectorXd y = l * z;
    std::size_t row = 0;
    for (auto& p : parts) {
      p.values.clear();
      for (const auto& point : p.points) {
        p.values.push_back(theta.signedDistance(point) + y[static_cast<Eigen::Index>(row++)]);
      }
    }
    // The sphere given the data, by the kernel under test.
    const PartObservationSet set(parts, model);
    GpisComponent component(model, set);
    for (std::uint32_t p = 0; p < parts.size(); ++p) {
      component.add(p);
    }
    component.setSphere(theta);
    move(component, prior, rng);
    theta = component.sphere();
    for (std::size_t f = 0; f < functions.size(); ++f) {
      batchMeans[f][static_cast<std::size_t>(it / perBatch)] += functions[f](theta) / perBatch;
    }
  }
  Moments m;
  for (const auto& b : batchMeans) {
    double mean = 0.0;
    for (const double v : b) {
      mean += v / batches;
    }
    double var = 0.0;
    for (const double v : b) {
      var += (v - mean) * (v - mean) / (batches - 1);
    }
    m.mean.push_back(mean);
    m.standardError.push_back(std::sqrt(var / batches));
  }
  return m;
}

/// E[r] and E[r²] under N(r₀, σ_r²) truncated to [minRadius, maxRadius], by the trapezoid rule.
std::pair<double, double> truncatedRadiusMoments(const GpisModel& model) {
  double mass = 0.0;
  double first = 0.0;
  double second = 0.0;
  const int steps = 20000;
  const double h = (model.maxRadius - model.minRadius) / steps;
  for (int i = 0; i <= steps; ++i) {
    const double r = model.minRadius + i * h;
    const double w = std::exp(-0.5 * std::pow((r - model.radiusPrior) / model.radiusPriorSigma, 2)) *
                     (i == 0 || i == steps ? 0.5 : 1.0);
    mass += w;
    first += w * r;
    second += w * r * r;
  }
  return {first / mass, second / mass};
}

struct Statistic {
  std::string name;
  std::function<double(const Sphere&)> f;
  double priorMean;
};

std::vector<Statistic> priorTests() {
  const GpisModel model;
  const auto [r1, r2] = truncatedRadiusMoments(model);
  const double uniformSecond = kHalfSide * kHalfSide / 3.0;  // E[c²] of U(−h, h)
  return {{"E[cx]", [](const Sphere& s) { return s.centre.x(); }, 0.0},
          {"E[cy]", [](const Sphere& s) { return s.centre.y(); }, 0.0},
          {"E[cz]", [](const Sphere& s) { return s.centre.z(); }, 0.0},
          {"E[r]", [](const Sphere& s) { return s.radius; }, r1},
          {"E[cx²]", [](const Sphere& s) { return s.centre.x() * s.centre.x(); }, uniformSecond},
          {"E[cz²]", [](const Sphere& s) { return s.centre.z() * s.centre.z(); }, uniformSecond},
          {"E[r²]", [](const Sphere& s) { return s.radius * s.radius; }, r2},
          {"E[cz r]", [](const Sphere& s) { return s.centre.z() * s.radius; }, 0.0}};
}

/// The largest |z| of the chain's means against the prior's, printing each.
double largestZ(const std::vector<Statistic>& tests, const Moments& m, const std::string& label) {
  double worst = 0.0;
  for (std::size_t i = 0; i < tests.size(); ++i) {
    const double z = (m.mean[i] - tests[i].priorMean) / m.standardError[i];
    std::cout << "[ measured ] " << label << " " << tests[i].name << ": chain " << m.mean[i] << ", prior "
              << tests[i].priorMean << ", z " << z << "\n";
    worst = std::max(worst, std::abs(z));
  }
  return worst;
}

std::vector<std::function<double(const Sphere&)>> functionsOf(const std::vector<Statistic>& tests) {
  std::vector<std::function<double(const Sphere&)>> out;
  for (const auto& t : tests) {
    out.push_back(t.f);
  }
  return out;
}

TEST(ShapeMovesGeweke, TheSuccessiveConditionalChainKeepsTheSpherePrior) {
  const std::vector<Statistic> tests = priorTests();
  ShapeMoves moves;
  const Moments m = successiveConditional(
      [&](GpisComponent& c, const ShapePrior& prior, core::Rng& rng) { sampleSphere(c, prior, rng, 2, moves); },
      functionsOf(tests), 400000, 11);
  std::cout << "[ measured ] acceptance " << static_cast<double>(moves.accepted) / static_cast<double>(moves.proposed)
            << "\n";
  // Eight statistics, fixed seed: each within 4 batch-means standard errors (a false alarm below 0.05 %).
  EXPECT_LT(largestZ(tests, m, "sampled"), 4.0);
  EXPECT_GT(moves.accepted, moves.proposed / 10) << "the moves must move for the test to mean anything";
}

TEST(ShapeMovesGeweke, AKernelForAnotherPosteriorFailsTheSameTest) {
  // The same moves targeting the posterior under a radius prior 2 mm off (r₀ 42 mm, not 40; a third of its sd): a
  // kernel that does not keep the model's posterior. The same test (|z| < 4) must reject it, or its passing above
  // would mean nothing.
  const std::vector<Statistic> tests = priorTests();
  ShapeMoves moves;
  const Moments m = successiveConditional(
      [&](GpisComponent& c, const ShapePrior& prior, core::Rng& rng) {
        ShapePrior wrong = prior;
        wrong.model.radiusPrior += 0.002;
        sampleSphere(c, wrong, rng, 2, moves);
      },
      functionsOf(tests), 100000, 11);
  EXPECT_GT(largestZ(tests, m, "wrong prior"), 4.0);
}

}  // namespace
}  // namespace pomeseg::segmentation
