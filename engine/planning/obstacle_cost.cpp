#include "engine/planning/obstacle_cost.h"

#include <algorithm>
#include <limits>

namespace pomeseg::planning {

ObstacleCost::ObstacleCost(const RobotBody& body, const DistanceField& field, double selfShift)
    : body_(body), field_(field), selfShift_(selfShift) {
  const auto& spheres = body_.spheres();
  selfPartners_.resize(spheres.size());
  basePartners_.resize(spheres.size());
  for (std::size_t a = 0; a < spheres.size(); ++a) {
    for (std::size_t b = 0; b < spheres.size(); ++b) {
      if (b != a && !body_.allowedContact(spheres[a].link, spheres[b].link)) {
        selfPartners_[a].push_back(b);
      }
    }
    if (!body_.allowedContact(0, spheres[a].link)) {
      for (std::size_t b = 0; b < body_.baseSpheres().size(); ++b) {
        basePartners_[a].push_back(b);
      }
    }
  }
}

const std::vector<SphereClearance>& ObstacleCost::evaluate(const robot::JointVector& q, bool withGradient) {
  body_.sphereCentres(q, centres_, withGradient ? &jacobians_ : nullptr);
  const auto& spheres = body_.spheres();
  out_.resize(spheres.size());
  for (std::size_t s = 0; s < spheres.size(); ++s) {
    SphereClearance& c = out_[s];
    c.centre = centres_[s];
    c.distance = field_.distance(centres_[s], withGradient ? &c.fieldGradient : nullptr) - spheres[s].radius;
    if (withGradient) {
      c.jacobian = jacobians_[s];
      c.gradient = c.fieldGradient.transpose() * c.jacobian;
    }
  }
  // Self clearance: against the fixed base and against links that must not touch.
  const auto& base = body_.baseSpheres();
  for (std::size_t s = 0; s < spheres.size(); ++s) {
    SphereClearance& c = out_[s];
    for (const std::size_t b : basePartners_[s]) {
      const Eigen::Vector3d d = centres_[s] - base[b].centre;
      const double norm = d.norm();
      const double value = norm - spheres[s].radius - base[b].radius + selfShift_;
      if (value < c.distance) {
        c.distance = value;
        if (withGradient && norm > 1e-9) {
          c.fieldGradient = d / norm;
          c.gradient = c.fieldGradient.transpose() * c.jacobian;
        }
      }
    }
    for (const std::size_t b : selfPartners_[s]) {
      const Eigen::Vector3d d = centres_[s] - centres_[b];
      const double norm = d.norm();
      const double value = norm - spheres[s].radius - spheres[b].radius + selfShift_;
      if (value < c.distance) {
        c.distance = value;
        if (withGradient && norm > 1e-9) {
          c.fieldGradient = d / norm;
          c.gradient = c.fieldGradient.transpose() * (c.jacobian - jacobians_[b]);
        }
      }
    }
  }
  return out_;
}

double ObstacleCost::minClearance(const robot::JointVector& q) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& c : evaluate(q, false)) {
    best = std::min(best, c.distance);
  }
  return best;
}

std::vector<robot::JointVector> straightLine(const robot::JointVector& start, const robot::JointVector& goal,
                                             int points) {
  std::vector<robot::JointVector> path;
  path.reserve(static_cast<std::size_t>(points));
  for (int i = 0; i < points; ++i) {
    const double t = points > 1 ? static_cast<double>(i) / (points - 1) : 1.0;
    path.emplace_back(start + t * (goal - start));
  }
  return path;
}

}  // namespace pomeseg::planning
