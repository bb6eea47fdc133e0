#include "engine/calibration/hand_eye.h"

#include "engine/core/error.h"

#include <Eigen/Geometry>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <unsupported/Eigen/NonLinearOptimization>
#include <unsupported/Eigen/NumericalDiff>

namespace pomeseg::calibration {
namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;
/// Views agree when the refined mount reprojects within this factor of the corners' own noise.
constexpr double kConsistentViews = 2.0;

/// The camera model in OpenCV's form.
struct CvCamera {
  cv::Mat matrix;
  cv::Mat distortion;
};

CvCamera cvCamera(const core::CameraIntrinsics& k) {
  CvCamera c;
  c.matrix = (cv::Mat_<double>(3, 3) << k.fx, 0.0, k.cx, 0.0, k.fy, k.cy, 0.0, 0.0, 1.0);
  const std::size_t n = k.distortionCoeffs.size();
  const bool pinholeFamily = k.distortionModel != "equidistant" && k.distortionModel != "kannala_brandt";
  c.distortion = cv::Mat::zeros(1, 5, CV_64F);
  if (pinholeFamily && (n == 4 || n == 5 || n == 8)) {
    c.distortion = cv::Mat(1, static_cast<int>(n), CV_64F);
    for (std::size_t i = 0; i < n; ++i) {
      c.distortion.at<double>(0, static_cast<int>(i)) = k.distortionCoeffs[i];
    }
  }
  return c;
}

std::vector<cv::Point3f> objectPoints(const BoardDetection& d) {
  std::vector<cv::Point3f> out;
  for (const auto& p : d.points) {
    out.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()));
  }
  return out;
}

std::vector<cv::Point2f> imagePoints(const BoardDetection& d) {
  std::vector<cv::Point2f> out;
  for (const auto& p : d.pixels) {
    out.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()));
  }
  return out;
}

core::Pose poseOf(const cv::Mat& rvec, const cv::Mat& tvec) {
  cv::Mat r;
  cv::Rodrigues(rvec, r);
  Eigen::Matrix3d rotation;
  Eigen::Vector3d translation;
  cv::cv2eigen(r, rotation);
  cv::cv2eigen(tvec.reshape(1, 3), translation);
  core::Pose pose = core::Pose::Identity();
  pose.linear() = rotation;
  pose.translation() = translation;
  return pose;
}

/// Pixels of the board's points seen by a camera, `cameraFromBoard` taking board coordinates into the camera's (in
/// double precision: the refinement differentiates it numerically).
std::vector<cv::Point2d> project(const BoardDetection& d, const core::Pose& cameraFromBoard, const CvCamera& camera) {
  cv::Mat r;
  cv::Mat rvec;
  cv::Mat tvec;
  cv::eigen2cv(Eigen::Matrix3d(cameraFromBoard.linear()), r);
  cv::Rodrigues(r, rvec);
  cv::eigen2cv(Eigen::Vector3d(cameraFromBoard.translation()), tvec);
  std::vector<cv::Point3d> points;
  for (const auto& p : d.points) {
    points.emplace_back(p.x(), p.y(), p.z());
  }
  std::vector<cv::Point2d> pixels;
  cv::projectPoints(points, rvec, tvec, camera.matrix, camera.distortion, pixels);
  return pixels;
}

/// The board's pose in every view's camera (board → camera), by solvePnP.
std::vector<core::Pose> boardPoses(const std::vector<CalibrationView>& views, const CvCamera& camera) {
  std::vector<core::Pose> out;
  for (const auto& v : views) {
    cv::Mat rvec;
    cv::Mat tvec;
    if (!cv::solvePnP(objectPoints(v.detection), imagePoints(v.detection), camera.matrix, camera.distortion, rvec,
                      tvec)) {
      throw core::InputError("frame " + std::to_string(v.frame), "the board's pose could not be solved (solvePnP)");
    }
    out.push_back(poseOf(rvec, tvec));
  }
  return out;
}

double squaredPixelError(const BoardDetection& d, const std::vector<cv::Point2d>& projected) {
  double sum = 0.0;
  for (std::size_t k = 0; k < projected.size(); ++k) {
    sum += (Eigen::Vector2d(projected[k].x, projected[k].y) - d.pixels[k]).squaredNorm();
  }
  return sum;
}

/// RMS pixel error of the corners reprojected from each view's own board pose: the corner noise, the floor any mount's
/// reprojection error can reach.
double cornerNoisePx(const std::vector<CalibrationView>& views, const std::vector<core::Pose>& boards,
                     const CvCamera& camera) {
  double sum = 0.0;
  std::size_t corners = 0;
  for (std::size_t i = 0; i < views.size(); ++i) {
    sum += squaredPixelError(views[i].detection, project(views[i].detection, boards[i], camera));
    corners += views[i].detection.pixels.size();
  }
  return std::sqrt(sum / static_cast<double>(corners));
}

/// The chordal mean of rotations (sign-aligned quaternion average) and the mean translation.
core::Pose meanPose(const std::vector<core::Pose>& poses) {
  Eigen::Vector4d sum = Eigen::Vector4d::Zero();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  const Eigen::Quaterniond first(poses.front().linear());
  for (const auto& p : poses) {
    Eigen::Quaterniond q(p.linear());
    if (q.dot(first) < 0.0) {
      q.coeffs() = -q.coeffs();
    }
    sum += q.coeffs();
    translation += p.translation();
  }
  core::Pose mean = core::Pose::Identity();
  mean.linear() = Eigen::Quaterniond(sum.normalized()).toRotationMatrix();
  mean.translation() = translation / static_cast<double>(poses.size());
  return mean;
}

/// Residuals of a mount; the board's mean place in base and per-view RMS pixel errors as by-products.
MountResidual residualOf(const core::Pose& handToCamera, const std::vector<CalibrationView>& views,
                         const std::vector<core::Pose>& boards, const CvCamera& camera,
                         core::Pose* baseToBoard = nullptr, std::vector<double>* perView = nullptr) {
  std::vector<core::Pose> inBase;
  for (std::size_t i = 0; i < views.size(); ++i) {
    inBase.push_back(views[i].hand * handToCamera * boards[i]);
  }
  const core::Pose mean = meanPose(inBase);
  MountResidual r;
  double pixels = 0.0;
  std::size_t corners = 0;
  for (std::size_t i = 0; i < views.size(); ++i) {
    const core::PoseDifference d = core::poseDifference(inBase[i], mean);
    r.spreadMm += d.translation * d.translation;
    r.spreadDeg += d.rotation * d.rotation;
    const core::Pose cameraFromBoard = (views[i].hand * handToCamera).inverse() * mean;
    const double e = squaredPixelError(views[i].detection, project(views[i].detection, cameraFromBoard, camera));
    pixels += e;
    corners += views[i].detection.pixels.size();
    if (perView != nullptr) {
      perView->push_back(std::sqrt(e / static_cast<double>(views[i].detection.pixels.size())));
    }
  }
  const auto n = static_cast<double>(views.size());
  r.spreadMm = 1000.0 * std::sqrt(r.spreadMm / n);
  r.spreadDeg = kDeg * std::sqrt(r.spreadDeg / n);
  r.reprojectionPx = std::sqrt(pixels / static_cast<double>(corners));
  if (baseToBoard != nullptr) {
    *baseToBoard = mean;
  }
  return r;
}

/// A small rigid motion from 6 numbers (rotation vector, translation).
core::Pose delta(const Eigen::Matrix<double, 6, 1>& x) {
  core::Pose d = core::Pose::Identity();
  const double angle = x.head<3>().norm();
  if (angle > 1e-15) {
    d.linear() = Eigen::AngleAxisd(angle, x.head<3>() / angle).toRotationMatrix();
  }
  d.translation() = x.tail<3>();
  return d;
}

/// Reprojection residuals of every corner for a mount and a board pose in base, both as corrections of a start, and
/// optionally for corrections of fx, fy, cx, cy (pixels): the board stands still in base while the known hand poses
/// move the camera towards and away from it, which pins the focal length better than the views alone.
struct JointReprojection {
  using Scalar = double;
  enum { InputsAtCompileTime = Eigen::Dynamic, ValuesAtCompileTime = Eigen::Dynamic };
  using InputType = Eigen::VectorXd;
  using ValueType = Eigen::VectorXd;
  using JacobianType = Eigen::MatrixXd;

  const std::vector<CalibrationView>* views = nullptr;
  core::CameraIntrinsics intrinsics0;
  bool intrinsicsToo = false;
  core::Pose mount0 = core::Pose::Identity();
  core::Pose board0 = core::Pose::Identity();
  int corners = 0;

  [[nodiscard]] int inputs() const { return intrinsicsToo ? 16 : 12; }
  [[nodiscard]] int values() const { return 2 * corners; }

  [[nodiscard]] core::CameraIntrinsics intrinsics(const Eigen::VectorXd& x) const {
    core::CameraIntrinsics k = intrinsics0;
    if (intrinsicsToo) {
      k.fx += x[12];
      k.fy += x[13];
      k.cx += x[14];
      k.cy += x[15];
    }
    return k;
  }

  [[nodiscard]] core::Pose mount(const Eigen::VectorXd& x) const { return mount0 * delta(x.head<6>()); }
  [[nodiscard]] core::Pose board(const Eigen::VectorXd& x) const { return board0 * delta(x.segment<6>(6)); }

  int operator()(const Eigen::VectorXd& x, Eigen::VectorXd& residuals) const {
    const core::Pose m = mount(x);
    const core::Pose b = board(x);
    const CvCamera camera = cvCamera(intrinsics(x));
    int k = 0;
    for (const auto& v : *views) {
      const std::vector<cv::Point2d> p = project(v.detection, (v.hand * m).inverse() * b, camera);
      for (std::size_t c = 0; c < p.size(); ++c) {
        residuals[k++] = p[c].x - v.detection.pixels[c].x();
        residuals[k++] = p[c].y - v.detection.pixels[c].y();
      }
    }
    return 0;
  }
};

double largestRotationDeg(const std::vector<CalibrationView>& views) {
  double largest = 0.0;
  for (std::size_t i = 0; i < views.size(); ++i) {
    for (std::size_t j = i + 1; j < views.size(); ++j) {
      largest = std::max(largest, core::poseDifference(views[i].hand, views[j].hand).rotation * kDeg);
    }
  }
  return largest;
}

/// The stated intrinsics refined on the board views (focal lengths, principal point, k1, k2).
core::CameraIntrinsics refinedIntrinsics(const std::vector<CalibrationView>& views, const core::CameraIntrinsics& k,
                                         bool distortionToo, double& rms) {
  std::vector<std::vector<cv::Point3f>> objects;
  std::vector<std::vector<cv::Point2f>> images;
  for (const auto& v : views) {
    objects.push_back(objectPoints(v.detection));
    images.push_back(imagePoints(v.detection));
  }
  CvCamera camera = cvCamera(k);
  cv::Mat distortion = camera.distortion.clone();
  int flags = cv::CALIB_USE_INTRINSIC_GUESS | cv::CALIB_FIX_K3 | cv::CALIB_FIX_TANGENT_DIST;
  if (!distortionToo || views.size() < 8) {
    flags |= cv::CALIB_FIX_K1 | cv::CALIB_FIX_K2;  // the stated distortion, as it is
  }
  std::vector<cv::Mat> rvecs;
  std::vector<cv::Mat> tvecs;
  rms =
      cv::calibrateCamera(objects, images, cv::Size(k.width, k.height), camera.matrix, distortion, rvecs, tvecs, flags);
  core::CameraIntrinsics out = k;
  out.fx = camera.matrix.at<double>(0, 0);
  out.fy = camera.matrix.at<double>(1, 1);
  out.cx = camera.matrix.at<double>(0, 2);
  out.cy = camera.matrix.at<double>(1, 2);
  if (distortionToo) {
    out.distortionModel = "plumb_bob";
    out.distortionCoeffs.assign(distortion.begin<double>(), distortion.end<double>());
  }
  return out;
}

}  // namespace

MountResidual mountResidual(const core::Pose& handToCamera, const std::vector<CalibrationView>& views,
                            const core::CameraIntrinsics& intrinsics) {
  if (views.empty()) {
    throw core::InputError("hand-eye calibration", "no views");
  }
  const CvCamera camera = cvCamera(intrinsics);
  return residualOf(handToCamera, views, boardPoses(views, camera), camera);
}

HandEyeResult calibrateHandEye(const std::vector<CalibrationView>& views, const core::CameraIntrinsics& intrinsics,
                               const HandEyeOptions& options) {
  if (views.size() < 3) {
    throw core::InputError("hand-eye calibration", "the board was found in " + std::to_string(views.size()) +
                                                       " view(s); at least 3 are needed (10–15 for millimetres)");
  }
  HandEyeResult result;
  result.largestRotationDeg = largestRotationDeg(views);
  if (result.largestRotationDeg < 5.0) {
    throw core::InputError("hand-eye calibration", "the hand turns by at most " +
                                                       std::to_string(result.largestRotationDeg) +
                                                       "° between views: the mount cannot be told from the motion "
                                                       "(turn the wrist about at least two axes, by 20° or more)");
  }
  if (result.largestRotationDeg < 20.0) {
    result.warnings.push_back("the hand turns by at most " + std::to_string(result.largestRotationDeg) +
                              "° between views; larger rotations about several axes give a better mount");
  }
  result.intrinsics = intrinsics;
  if (options.refineIntrinsics) {
    result.intrinsics = refinedIntrinsics(views, intrinsics, options.refineDistortion, result.intrinsicsRmsPx);
    const double focalChange = result.intrinsics.fx / intrinsics.fx - 1.0;
    if (std::abs(focalChange) > 0.005) {
      result.warnings.push_back("the camera's stated focal length is " + std::to_string(100.0 * focalChange) +
                                " % off the one these views measure: consider calibrating the camera's intrinsics");
    }
  }
  const CvCamera camera = cvCamera(result.intrinsics);
  const std::vector<core::Pose> boards = boardPoses(views, camera);
  CvCamera finalCamera = camera;  // the camera and board poses the chosen mount is reported with
  std::vector<core::Pose> finalBoards = boards;

  std::vector<cv::Mat> handR;
  std::vector<cv::Mat> handT;
  std::vector<cv::Mat> boardR;
  std::vector<cv::Mat> boardT;
  const auto toCv = [](const core::Pose& pose, std::vector<cv::Mat>& rotations, std::vector<cv::Mat>& translations) {
    cv::Mat r;  // fresh matrices per pose: eigen2cv writes into an existing buffer
    cv::Mat t;
    cv::eigen2cv(Eigen::Matrix3d(pose.linear()), r);
    cv::eigen2cv(Eigen::Vector3d(pose.translation()), t);
    rotations.push_back(r);
    translations.push_back(t);
  };
  for (std::size_t i = 0; i < views.size(); ++i) {
    toCv(views[i].hand, handR, handT);
    toCv(boards[i], boardR, boardT);
  }
  const std::array<std::pair<const char*, cv::HandEyeCalibrationMethod>, 5> methods = {{
      {"tsai", cv::CALIB_HAND_EYE_TSAI},
      {"park", cv::CALIB_HAND_EYE_PARK},
      {"horaud", cv::CALIB_HAND_EYE_HORAUD},
      {"andreff", cv::CALIB_HAND_EYE_ANDREFF},
      {"daniilidis", cv::CALIB_HAND_EYE_DANIILIDIS},
  }};
  for (const auto& [name, method] : methods) {
    cv::Mat r;
    cv::Mat t;
    try {
      cv::calibrateHandEye(handR, handT, boardR, boardT, r, t, method);
    } catch (const cv::Exception& e) {
      result.warnings.push_back(std::string(name) + " found no solution (" + e.err + ")");
      continue;
    }
    Eigen::Matrix3d rotation;
    Eigen::Vector3d translation;
    cv::cv2eigen(r, rotation);
    cv::cv2eigen(t, translation);
    if (!rotation.allFinite() || !translation.allFinite()) {
      result.warnings.push_back(std::string(name) + " found no solution");
      continue;
    }
    MethodResult m;
    m.method = name;
    m.handToCamera = core::Pose::Identity();
    m.handToCamera.linear() = Eigen::Quaterniond(rotation).normalized().toRotationMatrix();
    m.handToCamera.translation() = translation;
    m.residual = residualOf(m.handToCamera, views, boards, camera);
    result.methods.push_back(m);
  }
  if (result.methods.empty()) {
    throw core::InputError("hand-eye calibration", "no method found a mount from these views");
  }
  const auto byReprojection = [](const MethodResult& a, const MethodResult& b) {
    return a.residual.reprojectionPx < b.residual.reprojectionPx;
  };
  result.chosen = static_cast<std::size_t>(
      std::min_element(result.methods.begin(), result.methods.end(), byReprojection) - result.methods.begin());

  if (options.refine) {
    JointReprojection f;
    f.views = &views;
    f.intrinsics0 = result.intrinsics;
    f.intrinsicsToo = options.refineIntrinsics;
    f.mount0 = result.best().handToCamera;
    (void)residualOf(f.mount0, views, boards, camera, &f.board0);
    for (const auto& v : views) {
      f.corners += static_cast<int>(v.detection.pixels.size());
    }
    Eigen::NumericalDiff<JointReprojection> numeric(f);
    Eigen::LevenbergMarquardt<Eigen::NumericalDiff<JointReprojection>, double> solver(numeric);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(f.inputs());
    solver.minimize(x);
    MethodResult refined;
    refined.method = "refined";
    refined.handToCamera = f.mount(x);
    const core::CameraIntrinsics refinedK = f.intrinsics(x);
    const CvCamera refinedCamera = cvCamera(refinedK);
    const std::vector<core::Pose> refinedBoards = boardPoses(views, refinedCamera);
    refined.residual = residualOf(refined.handToCamera, views, refinedBoards, refinedCamera);
    // The refinement is the maximum-likelihood mount only when the hand poses are right: when the views disagree
    // with each other by much more than the corners' own noise, the arm's kinematics are off (encoder offsets, link
    // lengths) and the refinement would bend the mount and the intrinsics to absorb them. Then the closed form stays.
    const double noise = cornerNoisePx(views, refinedBoards, refinedCamera);
    result.cornerNoisePx = noise;
    if (refined.residual.reprojectionPx > result.best().residual.reprojectionPx) {
      result.warnings.push_back("the joint refinement did not improve on " + result.best().method + "; kept it");
    } else if (refined.residual.reprojectionPx > kConsistentViews * noise) {
      result.methods.push_back(refined);
      result.warnings.push_back("the arm's poses and the board disagree by " +
                                std::to_string(result.best().residual.spreadMm) + " mm RMS (reprojection " +
                                std::to_string(refined.residual.reprojectionPx) + " px against " +
                                std::to_string(noise) +
                                " px of corner noise): the arm's own kinematic calibration limits this mount to "
                                "about that; kept " +
                                result.best().method + " (the refinement would absorb the arm's error)");
    } else {
      result.methods.push_back(refined);
      result.chosen = result.methods.size() - 1;
      result.intrinsics = refinedK;
      finalCamera = refinedCamera;
      finalBoards = refinedBoards;
    }
  }
  (void)residualOf(result.best().handToCamera, views, finalBoards, finalCamera, &result.baseToBoard,
                   &result.viewReprojectionPx);
  return result;
}

}  // namespace pomeseg::calibration
