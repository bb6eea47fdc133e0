// The GPIS component's likelihoods against a dense reference written out from the formulas, and
// the sphere fit.
#include "engine/segmentation/gpis_component.h"
#include "engine/segmentation/part_observation_set.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace pomeseg::segmentation {
namespace {

/// Parts on a sphere patch (each 4 points), plus one far away.
std::vector<PartObservation> sphereParts(const Sphere& s, int count, unsigned seed, double noise = 0.001) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g;
  std::vector<PartObservation> out;
  for (int p = 0; p < count; ++p) {
    PartObservation o;
    o.part = static_cast<std::uint32_t>(p);
    const Eigen::Vector3d d = Eigen::Vector3d(0.4 * g(rng), 0.4 * g(rng), 1.0).normalized();
    o.normal = d;
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector3d dk = (d + 0.15 * Eigen::Vector3d(g(rng), g(rng), 0.0)).normalized();
      o.points.push_back(s.centre + (s.radius + noise * g(rng)) * dk);
    }
    o.centroid = o.points.front();
    out.push_back(o);
  }
  return out;
}

/// log N(y; m, K + σ² I) with the inverse and determinant (no Cholesky), y = 0 on the skin.
double denseLogMarginal(const GpisModel& model, const Sphere& sphere, const std::vector<Eigen::Vector3d>& x) {
  const auto n = static_cast<Eigen::Index>(x.size());
  Eigen::MatrixXd c(n, n);
  Eigen::VectorXd r(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    r[i] = 0.0 - sphere.signedDistance(x[static_cast<std::size_t>(i)]);
    for (Eigen::Index j = 0; j < n; ++j) {
      const double d2 = (x[static_cast<std::size_t>(i)] - x[static_cast<std::size_t>(j)]).squaredNorm();
      c(i, j) = model.signalSigma * model.signalSigma * std::exp(-d2 / (2.0 * model.lengthScale * model.lengthScale));
    }
    c(i, i) += model.noiseSigma * model.noiseSigma;
  }
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(c);
  return -0.5 * r.dot(lu.solve(r)) - 0.5 * std::log(lu.determinant()) -
         0.5 * static_cast<double>(n) * std::log(2.0 * std::numbers::pi);
}

std::vector<Eigen::Vector3d> pointsOf(const std::vector<PartObservation>& parts,
                                      const std::vector<std::uint32_t>& ids) {
  std::vector<Eigen::Vector3d> x;
  for (const auto id : ids) {
    x.insert(x.end(), parts[id].points.begin(), parts[id].points.end());
  }
  return x;
}

class GpisLikelihood : public ::testing::Test {
 protected:
  GpisModel model;
  Sphere truth{Eigen::Vector3d(0.1, -0.05, 0.6), 0.04};
  std::vector<PartObservation> raw = [this] {
    auto parts = sphereParts(truth, 8, 11);
    PartObservation far;
    far.part = 8;
    far.points = {Eigen::Vector3d(1, 1, 1), Eigen::Vector3d(1.01, 1, 1)};
    far.centroid = far.points.front();
    parts.push_back(far);
    return parts;
  }();
  PartObservationSet set{raw, model};
};

TEST_F(GpisLikelihood, MarginalMatchesTheDenseFormula) {
  GpisComponent c(model, set);
  for (std::uint32_t p = 0; p < 6; ++p) {
    c.add(p);
  }
  c.setSphere(truth);
  EXPECT_NEAR(c.marginalLogLikelihood(), denseLogMarginal(model, truth, pointsOf(raw, {0, 1, 2, 3, 4, 5})), 1e-7);
}

TEST_F(GpisLikelihood, PredictiveIsTheRatioOfDenseMarginals) {
  GpisComponent c(model, set);
  for (std::uint32_t p = 0; p < 6; ++p) {
    c.add(p);
  }
  c.setSphere(truth);
  const double expected = denseLogMarginal(model, truth, pointsOf(raw, {0, 1, 2, 3, 4, 5, 6})) -
                          denseLogMarginal(model, truth, pointsOf(raw, {0, 1, 2, 3, 4, 5}));
  EXPECT_NEAR(c.predictiveLogLikelihood(6), expected, 1e-7);
  // A part out of the kernel's reach: its predictive is its prior likelihood, exactly the dense ratio too.
  const double farExpected = denseLogMarginal(model, truth, pointsOf(raw, {0, 1, 2, 3, 4, 5, 8})) -
                             denseLogMarginal(model, truth, pointsOf(raw, {0, 1, 2, 3, 4, 5}));
  EXPECT_FALSE(c.withinReach(8));
  EXPECT_NEAR(c.predictiveLogLikelihood(8), farExpected, 1e-7);
  EXPECT_NEAR(c.priorLogLikelihood(8), denseLogMarginal(model, truth, raw[8].points), 1e-9);
}

TEST_F(GpisLikelihood, RemovingAPartMatchesADenseRefitOfTheRest) {
  GpisComponent c(model, set);
  for (std::uint32_t p = 0; p < 7; ++p) {
    c.add(p);
  }
  c.setSphere(truth);
  c.remove(2);
  c.remove(0);
  EXPECT_EQ(c.partCount(), 5U);
  EXPECT_EQ(c.observationCount(), 20);
  EXPECT_NEAR(c.marginalLogLikelihood(), denseLogMarginal(model, truth, pointsOf(raw, {1, 3, 4, 5, 6})), 1e-7);
  const double expected = denseLogMarginal(model, truth, pointsOf(raw, {1, 3, 4, 5, 6, 2})) -
                          denseLogMarginal(model, truth, pointsOf(raw, {1, 3, 4, 5, 6}));
  EXPECT_NEAR(c.predictiveLogLikelihood(2), expected, 1e-7);
}

TEST_F(GpisLikelihood, NaiveReferenceAgreesWithTheIncrementalComponent) {
  GpisComponent fast(model, set);
  GpisComponent naive(model, set, true);
  for (const std::uint32_t p : {3U, 1U, 4U, 0U, 5U}) {
    fast.add(p);
    naive.add(p);
  }
  fast.remove(1);
  naive.remove(1);
  fast.setSphere(truth);
  naive.setSphere(truth);
  EXPECT_NEAR(fast.marginalLogLikelihood(), naive.marginalLogLikelihood(), 1e-8);
  for (const std::uint32_t probe : {1U, 2U, 6U, 8U}) {
    EXPECT_NEAR(fast.predictiveLogLikelihood(probe), naive.predictiveLogLikelihood(probe), 1e-7) << probe;
  }
}

TEST_F(GpisLikelihood, PartsOnTheSphereScoreHigherThanPartsOffIt) {
  GpisComponent c(model, set);
  for (std::uint32_t p = 0; p < 6; ++p) {
    c.add(p);
  }
  c.setSphere(truth);
  auto shifted = raw;
  for (auto& p : shifted[6].points) {
    p += 0.02 * (p - truth.centre).normalized();  // 2 cm outside the skin
  }
  const PartObservationSet offSet(shifted, model);
  GpisComponent offC(model, offSet);
  for (std::uint32_t p = 0; p < 6; ++p) {
    offC.add(p);
  }
  offC.setSphere(truth);
  EXPECT_GT(c.predictiveLogLikelihood(6), offC.predictiveLogLikelihood(6) + 10.0);
}

TEST(SphereFit, RecoversTheSphereFromACapWithTheRadiusPrior) {
  const GpisModel model;
  const Sphere truth{Eigen::Vector3d(0.0, 0.0, 0.5), 0.043};
  std::vector<Eigen::Vector3d> points;
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  for (const auto& part : sphereParts(truth, 20, 3, 0.0005)) {
    points.insert(points.end(), part.points.begin(), part.points.end());
    normal += part.normal;
  }
  const Sphere start{points.front() - 0.04 * normal.normalized(), 0.04};
  const Sphere fit = fitSphere(points, normal, model, start);
  EXPECT_LT((fit.centre - truth.centre).norm(), 0.003);
  EXPECT_NEAR(fit.radius, truth.radius, 0.003);
}

TEST(SphereFit, KeepsTheRadiusInBoundsForAFlatPatch) {
  GpisModel model;
  std::vector<Eigen::Vector3d> flat;
  for (int i = -3; i <= 3; ++i) {
    for (int j = -3; j <= 3; ++j) {
      flat.emplace_back(0.005 * i, 0.005 * j, 0.5);
    }
  }
  const Sphere fit = fitSphere(flat, Eigen::Vector3d::UnitZ(), model, Sphere{Eigen::Vector3d(0, 0, 0.46), 0.04});
  EXPECT_GE(fit.radius, model.minRadius);
  EXPECT_LE(fit.radius, model.maxRadius);
  EXPECT_LT(fit.centre.z(), 0.5);  // inside, behind the patch as seen from +z
  EXPECT_TRUE(fit.centre.allFinite());
}

TEST(GpisModelKernel, IsSquaredExponentialAndVanishesBeyondItsReach) {
  const GpisModel model;
  const Eigen::Vector3d a(0, 0, 0);
  EXPECT_DOUBLE_EQ(model.kernel(a, a), model.signalSigma * model.signalSigma);
  const Eigen::Vector3d b(model.lengthScale, 0, 0);
  EXPECT_NEAR(model.kernel(a, b), model.signalSigma * model.signalSigma * std::exp(-0.5), 1e-15);
  EXPECT_LT(model.kernel(a, Eigen::Vector3d(model.kernelReach(), 0, 0)),
            1e-12 * model.signalSigma * model.signalSigma * 1.0001);
}

}  // namespace
}  // namespace pomeseg::segmentation
