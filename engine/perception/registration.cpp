#include "engine/perception/registration.h"

#include "engine/core/random.h"
#include "engine/perception/point_search.h"
#include "engine/perception/voxel_map.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <pcl/features/normal_3d_omp.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace pomeseg::perception {

struct RegistrationTarget::Impl {
  std::vector<Eigen::Vector3f> points;
  std::vector<Eigen::Vector3f> normals;
  std::unique_ptr<PointSearch> search;
};

RegistrationTarget::RegistrationTarget(const core::PointCloud& cloudInBase, const RegistrationOptions& options,
                                       bool alreadyReduced)
    : impl_(std::make_unique<Impl>()) {
  const core::PointCloud reduced = alreadyReduced ? cloudInBase : voxelDownsample(cloudInBase, options.voxel);
  if (reduced.size() > static_cast<std::size_t>(options.normalNeighbours)) {
    auto cloud = std::make_shared<pcl::PointCloud<pcl::PointNormal>>();
    cloud->points.resize(reduced.size());
    for (std::size_t i = 0; i < reduced.size(); ++i) {
      cloud->points[i].getVector3fMap() = reduced.points[i];
    }
    cloud->width = static_cast<std::uint32_t>(reduced.size());
    cloud->height = 1;
#if defined(__SANITIZE_THREAD__)
    // ThreadSanitizer cannot see libgomp's barriers (Debian's libgomp is not instrumented), so an OpenMP team reading
    // this thread's stack is reported once the stack is reused; one OpenMP thread keeps the sanitized build's reports
    // to our own threads.
    pcl::NormalEstimationOMP<pcl::PointNormal, pcl::PointNormal> estimation(1);
#else
    pcl::NormalEstimationOMP<pcl::PointNormal, pcl::PointNormal> estimation(workerCount(options.threads));
#endif
    estimation.setInputCloud(cloud);
    estimation.setKSearch(options.normalNeighbours);
    estimation.setSearchMethod(std::make_shared<pcl::search::KdTree<pcl::PointNormal>>());
    estimation.compute(*cloud);  // fills the normal fields in place
    for (const auto& p : cloud->points) {
      const Eigen::Vector3f n = p.getNormalVector3fMap();
      if (n.allFinite() && n.norm() > 0.5F) {  // points without a usable normal cannot anchor point-to-plane
        impl_->points.push_back(p.getVector3fMap());
        impl_->normals.push_back(n.normalized());
      }
    }
  }
  impl_->search = std::make_unique<PointSearch>(impl_->points);
}

RegistrationTarget::~RegistrationTarget() = default;

std::size_t RegistrationTarget::size() const {
  return impl_->points.size();
}

namespace {

using Vector6 = Eigen::Matrix<double, 6, 1>;
using Matrix6 = Eigen::Matrix<double, 6, 6>;

struct Normal {
  Matrix6 h = Matrix6::Zero();
  Vector6 g = Vector6::Zero();
  double residual2 = 0.0;
  std::size_t inliers = 0;
};

/// Gauss–Newton normal equations of point-to-plane residuals n·(T p − q) for the points within
/// `maxDistance` of the target, with a Huber weight beyond maxDistance / 2. The rotation is
/// linearised about `pivot` (the transformed source's centroid), which decouples it from the
/// translation: about the base origin, a metre away, the two are nearly collinear and Gauss–Newton
/// crawls.
Normal accumulate(const std::vector<Eigen::Vector3f>& source, const core::Pose& pose,
                  const RegistrationTarget::Impl& target, double maxDistance, int threads,
                  const Eigen::Vector3d& pivot) {
  const int workers = workerCount(threads);
  std::vector<Normal> partial(static_cast<std::size_t>(workers));
  const Eigen::Matrix3f r = pose.linear().cast<float>();
  const Eigen::Vector3f t = pose.translation().cast<float>();
  const auto max2 = static_cast<float>(maxDistance * maxDistance);
  const double huber = 0.5 * maxDistance;
  parallelFor(source.size(), workers, [&](std::size_t begin, std::size_t end, int worker) {
    Normal& acc = partial[static_cast<std::size_t>(worker)];
    for (std::size_t i = begin; i < end; ++i) {
      const Eigen::Vector3f p = r * source[i] + t;
      std::uint32_t index = 0;
      float d2 = 0.F;
      if (!target.search->nearest(p, index, d2) || d2 > max2) {
        continue;
      }
      const Eigen::Vector3d n = target.normals[index].cast<double>();
      const Eigen::Vector3d pd = p.cast<double>();
      const double e = n.dot(pd - target.points[index].cast<double>());
      Vector6 j;
      j.head<3>() = (pd - pivot).cross(n);  // d/dω of n·(exp(ω)(p − c) + c + τ)
      j.tail<3>() = n;
      const double w = std::abs(e) <= huber ? 1.0 : huber / std::abs(e);
      acc.h.selfadjointView<Eigen::Lower>().rankUpdate(j, w);
      acc.g += w * e * j;
      acc.residual2 += e * e;
      ++acc.inliers;
    }
  });
  Normal total;
  for (const Normal& p : partial) {
    total.h += p.h;
    total.g += p.g;
    total.residual2 += p.residual2;
    total.inliers += p.inliers;
  }
  total.h = total.h.selfadjointView<Eigen::Lower>();
  return total;
}

std::string fixed(double v, int digits) {
  char b[32];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

}  // namespace

RegistrationResult registerView(const core::PointCloud& sourceInCamera, const core::Pose& prior,
                                const RegistrationTarget& target, const RegistrationOptions& options,
                                const std::stop_token& stop) {
  RegistrationResult r;
  r.prior = prior;
  r.pose = prior;
  r.refined = prior;
  const auto& t = target.impl();
  r.targetPoints = t.points.size();
  if (!options.enabled) {
    r.decision = "registration disabled: the arm's pose is used";
    return r;
  }
  if (t.points.size() < 50) {
    r.decision = "the map has too few points to register against";
    return r;
  }
  // Source: down-sampled, then a fixed-seed random subset.
  const core::PointCloud reduced = voxelDownsample(sourceInCamera, options.voxel);
  std::vector<Eigen::Vector3f> source;
  source.reserve(reduced.size());
  for (const auto& p : reduced.points) {
    if (p.allFinite()) {
      source.push_back(p);
    }
  }
  core::Rng rng(7);
  if (source.size() > options.maxSourcePoints) {
    for (std::size_t i = 0; i < options.maxSourcePoints; ++i) {
      std::swap(source[i], source[static_cast<std::size_t>(rng.integer(static_cast<std::int64_t>(i),
                                                                       static_cast<std::int64_t>(source.size()) - 1))]);
    }
    source.resize(options.maxSourcePoints);
  }
  r.sourcePoints = source.size();
  if (source.size() < 50) {
    r.decision = "the view has too few points to register";
    return r;
  }

  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& p : source) {
    centroid += p.cast<double>();
  }
  centroid /= static_cast<double>(source.size());
  core::Pose pose = prior;
  bool converged = true;
  for (const double distance : options.distances) {
    bool stageConverged = false;
    double previousMse = -1.0;
    for (int it = 0; it < options.iterationsPerStage; ++it) {
      if (stop.stop_requested()) {
        r.decision = "cancelled";
        return r;
      }
      ++r.iterations;
      const Eigen::Vector3d pivot = pose * centroid;
      const Normal ne = accumulate(source, pose, t, distance, options.threads, pivot);
      if (ne.inliers < 6) {
        break;
      }
      // Damping: a small multiple of the mean curvature keeps unobservable directions still.
      const double lambda = 1e-6 * ne.h.trace() / 6.0 + 1e-12;
      const Vector6 step = -(ne.h + lambda * Matrix6::Identity()).ldlt().solve(ne.g);
      if (!step.allFinite()) {
        break;
      }
      core::Pose update = core::Pose::Identity();
      const double angle = step.head<3>().norm();
      if (angle > 1e-12) {
        update.linear() = Eigen::AngleAxisd(angle, step.head<3>() / angle).toRotationMatrix();
      }
      // p' = R (p - c) + c + τ
      update.translation() = pivot - update.linear() * pivot + step.tail<3>();
      pose = update * pose;
      // Converged: the update is negligible, or (as PCL's relative-MSE criterion) the residual has
      // stopped changing while the update is within three times the limits (jitter from
      // correspondences switching between equally good neighbours in sensor noise).
      const double mse = ne.residual2 / static_cast<double>(ne.inliers);
      const bool tiny = angle < options.convergedRotation && step.tail<3>().norm() < options.convergedTranslation;
      const bool settled = previousMse > 0.0 && std::abs(mse - previousMse) < 1e-2 * previousMse &&
                           angle < 3.0 * options.convergedRotation &&
                           step.tail<3>().norm() < 3.0 * options.convergedTranslation;
      previousMse = mse;
      if (tiny || settled) {
        stageConverged = true;
        break;
      }
    }
    converged = stageConverged;  // what counts is that the finest stage settled
  }
  pose.linear() = Eigen::Quaterniond(pose.linear()).normalized().toRotationMatrix();
  r.converged = converged;
  r.refined = pose;

  const double last = options.distances.empty() ? 0.01 : options.distances.back();
  const Normal final = accumulate(source, pose, t, 2.0 * last, options.threads, pose * centroid);
  r.inlierRatio = static_cast<double>(final.inliers) / static_cast<double>(source.size());
  r.rmsResidual = final.inliers > 0 ? std::sqrt(final.residual2 / static_cast<double>(final.inliers)) : INFINITY;
  const core::PoseDifference correction = core::poseDifference(prior, r.refined);
  r.correctionTranslation = correction.translation;
  r.correctionRotation = correction.rotation;

  if (!r.converged) {
    r.decision = "ICP did not converge: the arm's pose is kept";
  } else if (r.inlierRatio < options.minInlierRatio) {
    r.decision = "too little overlap with the map (" + fixed(100 * r.inlierRatio, 0) + "% of points, need " +
                 fixed(100 * options.minInlierRatio, 0) + "%): the arm's pose is kept";
  } else if (r.rmsResidual > options.maxRmsResidual) {
    r.decision = "residual " + fixed(r.rmsResidual * 1000, 2) + " mm is above " +
                 fixed(options.maxRmsResidual * 1000, 2) + " mm: the arm's pose is kept";
  } else if (r.correctionTranslation > options.maxCorrectionTranslation ||
             r.correctionRotation > options.maxCorrectionRotation) {
    r.decision = "implausible correction (" + fixed(r.correctionTranslation * 1000, 1) + " mm, " +
                 fixed(r.correctionRotation * 180 / std::numbers::pi, 2) +
                 " deg from the arm's pose): the arm's pose is kept";
  } else {
    r.accepted = true;
    r.pose = r.refined;
    r.decision = "accepted";
  }
  return r;
}

}  // namespace pomeseg::perception
