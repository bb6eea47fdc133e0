#include "engine/annotation/instance_spheres.h"

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include <cmath>
#include <map>

namespace pomeseg::annotation {

std::vector<InstanceSphere> fitInstanceSpheres(const core::PointCloud& cloud, const core::PointLabels& labels,
                                               const core::ClassTable& table, std::size_t minPoints) {
  std::map<std::uint16_t, std::vector<std::size_t>> members;
  for (std::size_t i = 0; i < labels.size() && i < cloud.size(); ++i) {
    const core::ClassTable::Entry* e = table.find(labels.classes[i]);
    if (labels.instances[i] != 0 && e != nullptr && e->things && core::isFinitePoint(cloud.points[i])) {
      members[labels.instances[i]].push_back(i);
    }
  }
  std::vector<InstanceSphere> out;
  for (const auto& [instance, points] : members) {
    if (points.size() < std::max<std::size_t>(minPoints, 5)) {
      continue;
    }
    // |p|² = 2 c·p + (r² − |c|²): linear in (c, d). Centred on the mean for conditioning.
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const std::size_t i : points) {
      mean += cloud.points[i].cast<double>();
    }
    mean /= static_cast<double>(points.size());
    const auto m = static_cast<Eigen::Index>(points.size());
    Eigen::MatrixXd a(m, 4);
    Eigen::VectorXd b(m);
    for (Eigen::Index k = 0; k < m; ++k) {
      const Eigen::Vector3d p = cloud.points[points[static_cast<std::size_t>(k)]].cast<double>() - mean;
      a.row(k) << 2.0 * p.x(), 2.0 * p.y(), 2.0 * p.z(), 1.0;
      b(k) = p.squaredNorm();
    }
    const Eigen::Matrix4d normal = a.transpose() * a;
    const Eigen::LDLT<Eigen::Matrix4d> solver(normal);
    if (solver.info() != Eigen::Success || !solver.isPositive() || std::abs(normal.determinant()) < 1e-30) {
      continue;
    }
    const Eigen::Vector4d x = solver.solve(a.transpose() * b);
    const Eigen::Vector3d c = x.head<3>();
    const double r2 = x(3) + c.squaredNorm();
    if (!(r2 > 0.0) || !x.allFinite()) {
      continue;
    }
    InstanceSphere s;
    s.instance = instance;
    s.classId = labels.classes[points.front()];
    s.centre = mean + c;
    s.radius = std::sqrt(r2);
    s.points = points.size();
    double sum = 0.0;
    for (const std::size_t i : points) {
      const double d = (cloud.points[i].cast<double>() - s.centre).norm() - s.radius;
      sum += d * d;
    }
    s.rms = std::sqrt(sum / static_cast<double>(points.size()));
    // Covariance of the linear fit: σ² (AᵀA)⁻¹, σ² from its residuals.
    const double dof = std::max<double>(1.0, static_cast<double>(m) - 4.0);
    const double sigma2 = (a * x - b).squaredNorm() / dof;
    const Eigen::Matrix4d cov = sigma2 * solver.solve(Eigen::Matrix4d::Identity());
    s.centreStd = cov.diagonal().head<3>().cwiseMax(0.0).cwiseSqrt();
    // r = sqrt(d + |c|²): first-order propagation.
    Eigen::Vector4d grad;
    grad << c / s.radius, 0.5 / s.radius;
    s.radiusStd = std::sqrt(std::max(0.0, grad.dot(cov * grad)));
    out.push_back(s);
  }
  return out;
}

nlohmann::json applesJsonFromSpheres(const std::vector<InstanceSphere>& spheres, const core::ClassTable& table,
                                     const std::string& frame) {
  const core::ClassTable::Entry* apple = table.find(std::string("apple"));
  nlohmann::json apples = nlohmann::json::array();
  for (const auto& s : spheres) {
    if (apple == nullptr || s.classId != apple->id) {
      continue;
    }
    constexpr double kZ90 = 1.6448536269514722;
    apples.push_back({{"id", s.instance},
                      {"center", {s.centre.x(), s.centre.y(), s.centre.z()}},
                      {"center_std", {s.centreStd.x(), s.centreStd.y(), s.centreStd.z()}},
                      {"radius", s.radius},
                      {"radius_ci", {s.radius - kZ90 * s.radiusStd, s.radius + kZ90 * s.radiusStd}},
                      {"n_parts", 0},
                      {"probability", 1.0},
                      {"n_points", s.points},
                      {"rms_m", s.rms},
                      {"source", "labels"}});
  }
  return {{"frame", frame}, {"units", "m"}, {"apples", apples}};
}

}  // namespace pomeseg::annotation
