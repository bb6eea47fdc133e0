#include "engine/annotation/instance_split.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <limits>

namespace pomeseg::annotation {

std::vector<std::uint32_t> splitInTwo(const core::PointCloud& cloud, const std::vector<std::uint32_t>& points) {
  std::vector<std::uint32_t> finite;
  for (const std::uint32_t p : points) {
    if (p < cloud.size() && cloud.points[p].allFinite()) {
      finite.push_back(p);
    }
  }
  if (finite.size() < 2) {
    return {};
  }
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const std::uint32_t p : finite) {
    mean += cloud.points[p].cast<double>();
  }
  mean /= static_cast<double>(finite.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const std::uint32_t p : finite) {
    const Eigen::Vector3d d = cloud.points[p].cast<double>() - mean;
    scatter += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(scatter);
  const Eigen::Vector3d axis = eigen.eigenvectors().col(2);
  double lo = std::numeric_limits<double>::max();
  double hi = std::numeric_limits<double>::lowest();
  Eigen::Vector3d a = mean;
  Eigen::Vector3d b = mean;
  for (const std::uint32_t p : finite) {
    const Eigen::Vector3d x = cloud.points[p].cast<double>();
    const double t = axis.dot(x - mean);
    if (t < lo) {
      lo = t;
      a = x;
    }
    if (t > hi) {
      hi = t;
      b = x;
    }
  }
  if (!(hi - lo > 1e-9)) {
    return {};
  }
  std::vector<char> inB(finite.size(), 0);
  for (int iteration = 0; iteration < 50; ++iteration) {
    bool changed = false;
    Eigen::Vector3d sumA = Eigen::Vector3d::Zero();
    Eigen::Vector3d sumB = Eigen::Vector3d::Zero();
    std::size_t countA = 0;
    std::size_t countB = 0;
    for (std::size_t k = 0; k < finite.size(); ++k) {
      const Eigen::Vector3d x = cloud.points[finite[k]].cast<double>();
      const char b2 = (x - b).squaredNorm() < (x - a).squaredNorm() ? 1 : 0;
      changed = changed || b2 != inB[k];
      inB[k] = b2;
      (b2 != 0 ? sumB : sumA) += x;
      ++(b2 != 0 ? countB : countA);
    }
    if (countA == 0 || countB == 0) {
      return {};
    }
    a = sumA / static_cast<double>(countA);
    b = sumB / static_cast<double>(countB);
    if (!changed && iteration > 0) {
      break;
    }
  }
  // The cluster without the first (finite) point is the one split off.
  const char firstSide = inB[0];
  std::vector<std::uint32_t> out;
  for (std::size_t k = 0; k < finite.size(); ++k) {
    if (inB[k] != firstSide) {
      out.push_back(finite[k]);
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace pomeseg::annotation
