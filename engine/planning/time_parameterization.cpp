#include "engine/planning/time_parameterization.h"

#include "engine/core/error.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace pomeseg::planning {
namespace {

using Vec = robot::JointVector;

/// One piece of the geometric path: a straight segment or a circular arc, by arc length.
struct Piece {
  bool arc = false;
  double length = 0.0;
  Vec start = Vec::Zero();      ///< linear: start; arc: centre
  Vec direction = Vec::Zero();  ///< linear: unit direction; arc: x axis
  Vec y = Vec::Zero();          ///< arc: y axis
  double radius = 0.0;

  void evaluate(double s, Vec& q, Vec& dq, Vec& ddq) const {
    if (!arc) {
      q = start + s * direction;
      dq = direction;
      ddq.setZero();
      return;
    }
    const double angle = s / radius;
    q = start + radius * (direction * std::cos(angle) + y * std::sin(angle));
    dq = -direction * std::sin(angle) + y * std::cos(angle);
    ddq = -(direction * std::cos(angle) + y * std::sin(angle)) / radius;
  }
};

std::vector<Piece> buildPath(const std::vector<Vec>& waypoints, double maxDeviation) {
  std::vector<Piece> pieces;
  if (waypoints.size() < 2) {
    return pieces;
  }
  Vec cursor = waypoints.front();
  for (std::size_t i = 1; i < waypoints.size(); ++i) {
    const Vec& corner = waypoints[i];
    Vec linearEnd = corner;
    Piece blend;
    bool hasBlend = false;
    Vec resume = corner;
    if (i + 1 < waypoints.size() && maxDeviation > 0.0) {
      const Vec a = (corner - waypoints[i - 1]).normalized();
      const Vec b = (waypoints[i + 1] - corner).normalized();
      const double cosine = std::clamp(a.dot(b), -1.0, 1.0);
      const double alpha = std::acos(cosine);
      if (alpha > 1e-6 && alpha < std::numbers::pi - 1e-6) {
        const double l = std::min({0.5 * (corner - waypoints[i - 1]).norm(), 0.5 * (waypoints[i + 1] - corner).norm(),
                                   maxDeviation * std::sin(0.5 * alpha) / (1.0 - std::cos(0.5 * alpha))});
        const double r = l / std::tan(0.5 * alpha);
        const Vec centre = corner + (b - a).normalized() * r / std::cos(0.5 * alpha);
        blend.arc = true;
        blend.start = centre;
        blend.direction = (corner - l * a - centre).normalized();
        blend.y = a;
        blend.radius = r;
        blend.length = r * alpha;
        hasBlend = blend.length > 1e-9;
        if (hasBlend) {
          linearEnd = corner - l * a;
          resume = corner + l * b;
        }
      }
    }
    const double length = (linearEnd - cursor).norm();
    if (length > 1e-9) {
      Piece line;
      line.start = cursor;
      line.direction = (linearEnd - cursor) / length;
      line.length = length;
      pieces.push_back(line);
    }
    if (hasBlend) {
      pieces.push_back(blend);
    }
    cursor = resume;
  }
  return pieces;
}

/// Range of s̈ keeping every joint's acceleration within limits at (q', q'', ṡ); empty when lo > hi.
std::pair<double, double> accelerationRange(const Vec& dq, const Vec& ddq, double sdot, const Vec& aMax) {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  const double sdot2 = sdot * sdot;
  for (int j = 0; j < robot::kJoints; ++j) {
    const double c = ddq[j] * sdot2;
    if (std::abs(dq[j]) < 1e-9) {
      if (std::abs(c) > aMax[j]) {
        return {1.0, -1.0};
      }
      continue;
    }
    double a = (-aMax[j] - c) / dq[j];
    double b = (aMax[j] - c) / dq[j];
    if (a > b) {
      std::swap(a, b);
    }
    lo = std::max(lo, a);
    hi = std::min(hi, b);
  }
  return {lo, hi};
}

}  // namespace

robot::JointTrajectory timeParameterize(const robot::SawyerModel& model, const std::vector<Vec>& input,
                                        const TimeParameterizationOptions& options) {
  if (input.empty()) {
    throw core::InputError("path", "an empty path cannot be timed");
  }
  std::vector<Vec> waypoints;
  for (const auto& q : input) {
    if (!q.allFinite()) {
      throw core::InputError("path", "a waypoint has a non-finite joint value");
    }
    if (waypoints.empty() || (q - waypoints.back()).norm() > 1e-5) {
      waypoints.push_back(q);
    }
  }
  robot::JointTrajectory trajectory;
  const Vec vMax = model.velocityLimits() * options.velocityScale;
  const Vec aMax = model.accelerationLimits() * options.accelerationScale;
  const std::vector<Piece> pieces = buildPath(waypoints, options.maxDeviation);
  double total = 0.0;
  for (const auto& p : pieces) {
    total += p.length;
  }
  if (pieces.empty() || total < 1e-9) {
    robot::TrajectoryPoint point;
    point.positions = input.front();
    point.velocities = Vec::Zero();
    point.accelerations = Vec::Zero();
    trajectory.points.push_back(point);
    return trajectory;
  }

  // Integration grid over the path length; each grid point knows its piece.
  const int steps = std::max(2, static_cast<int>(std::ceil(total / options.pathStep)));
  const double ds = total / steps;
  std::vector<Vec> q(static_cast<std::size_t>(steps) + 1);
  std::vector<Vec> dq(q.size());
  std::vector<Vec> ddq(q.size());
  {
    std::size_t piece = 0;
    double pieceStart = 0.0;
    for (int k = 0; k <= steps; ++k) {
      const double s = std::min(total, k * ds);
      while (piece + 1 < pieces.size() && s > pieceStart + pieces[piece].length) {
        pieceStart += pieces[piece].length;
        ++piece;
      }
      pieces[piece].evaluate(std::clamp(s - pieceStart, 0.0, pieces[piece].length), q[static_cast<std::size_t>(k)],
                             dq[static_cast<std::size_t>(k)], ddq[static_cast<std::size_t>(k)]);
    }
  }
  // Limit curve: velocity bound and the largest ṡ at which some s̈ is feasible.
  std::vector<double> limit(q.size());
  for (std::size_t k = 0; k < q.size(); ++k) {
    double v = std::numeric_limits<double>::infinity();
    for (int j = 0; j < robot::kJoints; ++j) {
      if (std::abs(dq[k][j]) > 1e-9) {
        v = std::min(v, vMax[j] / std::abs(dq[k][j]));
      }
    }
    double lo = 0.0;
    double hi = std::min(v, 100.0);
    if (const auto r = accelerationRange(dq[k], ddq[k], hi, aMax); r.first > r.second) {
      for (int it = 0; it < 40; ++it) {
        const double mid = 0.5 * (lo + hi);
        const auto range = accelerationRange(dq[k], ddq[k], mid, aMax);
        (range.first <= range.second ? lo : hi) = mid;
      }
      hi = lo;
    }
    limit[k] = hi;
  }
  // Forward pass (maximal acceleration), then backward pass (maximal deceleration).
  std::vector<double> sdot2(q.size(), 0.0);
  for (std::size_t k = 0; k + 1 < q.size(); ++k) {
    const auto range = accelerationRange(dq[k], ddq[k], std::sqrt(sdot2[k]), aMax);
    const double acc = range.first <= range.second ? std::max(range.second, 0.0) : 0.0;
    sdot2[k + 1] = std::min(sdot2[k] + 2.0 * ds * acc, limit[k + 1] * limit[k + 1]);
  }
  sdot2.back() = 0.0;
  for (std::size_t k = q.size() - 1; k > 0; --k) {
    const auto range = accelerationRange(dq[k], ddq[k], std::sqrt(sdot2[k]), aMax);
    const double dec = range.first <= range.second ? std::min(range.first, 0.0) : 0.0;
    sdot2[k - 1] = std::min(sdot2[k - 1], sdot2[k] - 2.0 * ds * dec);
  }
  std::vector<double> sdot(q.size());
  std::vector<double> time(q.size(), 0.0);
  for (std::size_t k = 0; k < q.size(); ++k) {
    sdot[k] = std::sqrt(std::max(0.0, sdot2[k]));
  }
  for (std::size_t k = 0; k + 1 < q.size(); ++k) {
    const double mean = sdot[k] + sdot[k + 1];
    time[k + 1] = time[k] + (mean > 1e-12 ? 2.0 * ds / mean : 0.0);
  }
  // Sample every sampleDt and at the end.
  const double duration = time.back();
  std::size_t k = 0;
  const auto sampleAt = [&](double t) {
    while (k + 2 < time.size() && time[k + 1] < t) {
      ++k;
    }
    const double span = time[k + 1] - time[k];
    const double f = span > 1e-12 ? std::clamp((t - time[k]) / span, 0.0, 1.0) : 1.0;
    const double sd = sdot[k] + f * (sdot[k + 1] - sdot[k]);
    const double sdd = (sdot2[k + 1] - sdot2[k]) / (2.0 * ds);
    const Vec pos = q[k] + f * (q[k + 1] - q[k]);
    const Vec tangent = dq[k] + f * (dq[k + 1] - dq[k]);
    const Vec curvature = ddq[k] + f * (ddq[k + 1] - ddq[k]);
    robot::TrajectoryPoint point;
    point.time = t;
    point.positions = pos;
    point.velocities = Vec(tangent * sd);
    point.accelerations = Vec(tangent * sdd + curvature * sd * sd);
    return point;
  };
  const int samples = std::max(1, static_cast<int>(std::ceil(duration / options.sampleDt - 1e-9)));
  for (int i = 0; i <= samples; ++i) {
    const double t = std::min(duration, i * options.sampleDt);
    trajectory.points.push_back(sampleAt(t));
  }
  trajectory.points.front().positions = input.front();
  trajectory.points.front().velocities = Vec::Zero();
  trajectory.points.front().accelerations = Vec::Zero();
  trajectory.points.back().time = duration;
  trajectory.points.back().positions = waypoints.back();
  trajectory.points.back().velocities = Vec::Zero();
  trajectory.points.back().accelerations = Vec::Zero();
  return trajectory;
}

LimitUsage limitUsage(const robot::SawyerModel& model, const robot::JointTrajectory& trajectory) {
  LimitUsage usage;
  const Vec v = model.velocityLimits();
  const Vec a = model.accelerationLimits();
  for (const auto& p : trajectory.points) {
    if (p.velocities) {
      usage.velocity = std::max(usage.velocity, (p.velocities->cwiseAbs().array() / v.array()).maxCoeff());
    }
    if (p.accelerations) {
      usage.acceleration = std::max(usage.acceleration, (p.accelerations->cwiseAbs().array() / a.array()).maxCoeff());
    }
  }
  return usage;
}

}  // namespace pomeseg::planning
