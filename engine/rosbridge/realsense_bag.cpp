#include "engine/rosbridge/realsense_bag.h"

#include "engine/core/error.h"
#include "engine/rosbridge/image_messages.h"
#include "engine/rosbridge/ros_bag.h"
#include "engine/session/session_writer.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <utility>

namespace pomeseg::rosbridge {
namespace {

constexpr double kSr300DepthUnit = 0.000124986647;

/// The stream a topic belongs to: "/device_0/sensor_0/Depth_0" for ".../image/data",
/// ".../info/camera_info" and ".../tf/0"; "/camera/color" for "/camera/color/image_raw" and
/// "/camera/color/camera_info".
std::string streamOf(const std::string& topic) {
  for (const char* suffix : {"/image/data", "/info/camera_info", "/image_raw", "/camera_info", "/image_rect_raw"}) {
    const std::string s(suffix);
    if (topic.size() > s.size() && topic.compare(topic.size() - s.size(), s.size(), s) == 0) {
      return topic.substr(0, topic.size() - s.size());
    }
  }
  if (const auto tf = topic.find("/tf/"); tf != std::string::npos) {
    return topic.substr(0, tf);
  }
  return topic;
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

bool isDepthStream(const std::string& stream) {
  return lower(stream).find("depth") != std::string::npos;
}
bool isColorStream(const std::string& stream) {
  return lower(stream).find("color") != std::string::npos;
}

Eigen::Isometry3d isometryOf(const BagTransform& t) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() =
      Eigen::Quaterniond(t.rotation[3], t.rotation[0], t.rotation[1], t.rotation[2]).normalized().toRotationMatrix();
  out.translation() = Eigen::Vector3d(t.translation[0], t.translation[1], t.translation[2]);
  return out;
}

/// The pixels [first, last] of an image `size` pixels wide whose centres lie in [low, high] (projected coordinates,
/// which a recording's calibration can put anywhere, NaN included); first > last when there are none.
std::pair<int, int> pixelSpan(double low, double high, int size) {
  if (std::isnan(low) || std::isnan(high)) {
    return {1, 0};
  }
  const double first = std::max(0.0, std::ceil(low));
  const double last = std::min(static_cast<double>(size) - 1.0, std::floor(high));
  if (first > last) {
    return {1, 0};
  }
  return {static_cast<int>(first), static_cast<int>(last)};
}

/// RosError texts start with the file name already.
core::InputError bagError(const std::string& file, const RosError& e) {
  std::string what = e.what();
  if (what.rfind(file + ": ", 0) == 0) {
    what = what.substr(file.size() + 2);
  } else if (what.rfind(file + " ", 0) == 0) {
    what = what.substr(file.size() + 1);
  }
  return core::InputError(file, what);
}

/// The element of [begin, end) (ascending by `key`) nearest to `t`, and its distance; (end, ∞) when empty.
template <typename It, typename Key>
std::pair<It, double> nearestTo(It begin, It end, double t, Key key) {
  const It after = std::lower_bound(begin, end, t, [&](const auto& e, double v) { return key(e) < v; });
  std::pair<It, double> best{end, std::numeric_limits<double>::infinity()};
  for (It c = after == begin ? after : std::prev(after); c != end && c <= after; ++c) {
    if (std::abs(key(*c) - t) < best.second) {
      best = {c, std::abs(key(*c) - t)};
    }
  }
  return best;
}

/// The median gap between consecutive stamps (sorted), 0 with fewer than two.
double medianInterval(const std::vector<double>& sortedStamps) {
  std::vector<double> gaps;
  for (std::size_t i = 1; i < sortedStamps.size(); ++i) {
    gaps.push_back(sortedStamps[i] - sortedStamps[i - 1]);
  }
  if (gaps.empty()) {
    return 0.0;
  }
  std::nth_element(gaps.begin(), gaps.begin() + static_cast<std::ptrdiff_t>(gaps.size() / 2), gaps.end());
  return gaps[gaps.size() / 2];
}

/// The tf tree of a recording: each child frame's pose in its parent.
struct TfTree {
  std::map<std::string, std::pair<std::string, Eigen::Isometry3d>> parentOf;  ///< child → (parent, T_parent_child)

  /// The pose of `frame` in the root of its tree, and that root; nullopt for an unknown frame or a cycle.
  [[nodiscard]] std::optional<std::pair<std::string, Eigen::Isometry3d>> inRoot(const std::string& frame) const {
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    std::string at = frame;
    for (std::size_t hops = 0; hops <= parentOf.size(); ++hops) {
      const auto it = parentOf.find(at);
      if (it == parentOf.end()) {
        return hops == 0 ? std::nullopt : std::optional(std::pair{at, pose});
      }
      pose = it->second.second * pose;
      at = it->second.first;
    }
    return std::nullopt;  // a cycle
  }
  /// T with p_to = T · p_from, when both frames are in one tree.
  [[nodiscard]] std::optional<Eigen::Isometry3d> between(const std::string& from, const std::string& to) const {
    const auto a = inRoot(from);
    const auto b = inRoot(to);
    if (!a || !b || a->first != b->first) {
      return std::nullopt;
    }
    return b->second.inverse() * a->second;
  }
};

struct Streams {
  std::map<std::string, BagCameraInfo> infos;
  std::map<std::string, Eigen::Isometry3d> extrinsics;
  TfTree tf;
  std::map<std::string, std::string> frameIds;        ///< stream → its images' header.frame_id
  std::map<std::string, std::vector<double>> stamps;  ///< image stamps per stream
  std::map<std::string, std::string> encodings;
  std::vector<std::pair<double, robot::JointVector>> joints;
  std::optional<double> depthUnits;
};

}  // namespace

BagImportSummary importRealSenseBag(const std::filesystem::path& bag, const std::filesystem::path& session,
                                    const BagImportOptions& options, bool overwrite) {
  const std::string file = bag.string();
  Streams s;
  const auto& names = robot::SawyerModel::jointNames();
  // Pass 1: streams, calibration, options, joint states and image stamps (image data is dropped).
  BagVisitor scan;
  scan.cameraInfo = [&](const BagCameraInfo& info) { s.infos.emplace(streamOf(info.topic), info); };
  scan.transform = [&](const BagTransform& t) { s.extrinsics[streamOf(t.topic)] = isometryOf(t); };
  scan.tf = [&](const BagTfTransform& t) {
    if (!t.parent.empty() && !t.child.empty() && t.parent != t.child) {
      s.tf.parentOf[t.child] = {t.parent, isometryOf(BagTransform{t.topic, t.translation, t.rotation})};
    }
  };
  scan.value = [&](const BagValue& v) {
    std::string t = lower(v.topic);
    std::replace(t.begin(), t.end(), ' ', '_');
    if (t.find("depth_units") != std::string::npos && v.value > 0.0) {
      s.depthUnits = v.value;
    }
  };
  const std::vector<std::string> armJoints(names.begin(), names.end());
  scan.jointState = [&](const BagJointState& j) {
    if (std::vector<double> q; positionsOf(j.names, j.positions, armJoints, q)) {
      s.joints.emplace_back(j.stamp, robot::JointVector(Eigen::Map<const robot::JointVector>(q.data())));
    }
  };
  scan.image = [&](const BagImage& image) {
    const std::string stream = streamOf(image.topic);
    s.stamps[stream].push_back(image.stamp);
    s.encodings[stream] = image.encoding;
    if (!image.frameId.empty()) {
      s.frameIds.emplace(stream, image.frameId);
    }
  };
  try {
    readBag(file, scan);
  } catch (const RosError& e) {
    throw bagError(file, e);
  }
  std::string depthStream;
  std::string colorStream;
  for (const auto& [stream, stamps] : s.stamps) {
    const std::string& encoding = s.encodings[stream];
    if (isDepthStream(stream) && depthStream.empty()) {
      if (!isDepthEncoding(encoding)) {
        throw core::InputError(file,
                               stream + ": depth encoding '" + encoding + "' is not supported (16UC1, mono16, 32FC1)");
      }
      depthStream = stream;
    } else if (isColorStream(stream) && colorStream.empty()) {
      if (!isColorEncoding(encoding)) {
        throw core::InputError(
            file, stream + ": colour encoding '" + encoding + "' is not supported (rgb8, bgr8, rgba8, bgra8)");
      }
      colorStream = stream;
    }
  }
  if (depthStream.empty() || colorStream.empty()) {
    throw core::InputError(file, std::string("no ") + (depthStream.empty() ? "depth" : "colour") +
                                     " image stream (sensor_msgs/Image on a topic naming Depth / Color)");
  }
  for (const std::string& stream : {depthStream, colorStream}) {
    if (!s.infos.contains(stream)) {
      throw core::InputError(file, stream + ": no CameraInfo (intrinsics) for this stream");
    }
  }
  BagImportSummary summary;
  summary.depthTopic = depthStream;
  summary.colorTopic = colorStream;
  summary.depthImages = s.stamps[depthStream].size();
  summary.colorImages = s.stamps[colorStream].size();
  const bool realsenseLayout = depthStream.rfind("/device_", 0) == 0;
  summary.depthUnits = options.depthUnits > 0.0 ? options.depthUnits
                       : s.depthUnits           ? *s.depthUnits
                       : realsenseLayout        ? kSr300DepthUnit
                                                : 0.001;
  const core::CameraIntrinsics depthK = intrinsicsOf(s.infos[depthStream]);
  core::CameraIntrinsics colorK = intrinsicsOf(s.infos[colorStream]);
  colorK.depthScale = s.encodings[depthStream] == "32FC1" ? kSr300DepthUnit : summary.depthUnits;
  summary.camera = colorK;
  // Aligned: already in the colour camera's geometry (by name or by identical intrinsics), and of its size.
  summary.aligned = depthK.width == colorK.width && depthK.height == colorK.height &&
                    (lower(depthStream).find("aligned") != std::string::npos ||
                     (std::abs(depthK.fx - colorK.fx) < 1e-6 && std::abs(depthK.fy - colorK.fy) < 1e-6 &&
                      std::abs(depthK.cx - colorK.cx) < 1e-6 && std::abs(depthK.cy - colorK.cy) < 1e-6));
  // The pairs: each depth image with the nearest colour image within the tolerance.
  std::vector<double>& colorStamps = s.stamps[colorStream];
  std::sort(colorStamps.begin(), colorStamps.end());  // file order need not be time order
  std::sort(s.stamps[depthStream].begin(), s.stamps[depthStream].end());
  summary.syncTolerance =
      options.syncTolerance > 0.0
          ? options.syncTolerance
          : std::clamp(0.75 * std::max(medianInterval(s.stamps[depthStream]), medianInterval(colorStamps)), 0.02, 0.5);
  std::map<double, double> pairOfDepth;  // depth stamp -> colour stamp
  double nearestMiss = std::numeric_limits<double>::infinity();
  for (const double d : s.stamps[depthStream]) {
    const auto [c, gap] = nearestTo(colorStamps.begin(), colorStamps.end(), d, [](double v) { return v; });
    if (gap <= summary.syncTolerance) {
      pairOfDepth[d] = *c;
    } else {
      ++summary.unmatched;
      nearestMiss = std::min(nearestMiss, gap);
    }
  }
  if (pairOfDepth.empty()) {
    throw core::InputError(file,
                           "depth and colour are out of sync: no colour image within " +
                               formatNumber(summary.syncTolerance * 1000.0) + " ms of a depth image (nearest " +
                               (std::isfinite(nearestMiss)
                                    ? formatNumber(nearestMiss * 1000.0) + " ms: widen the pairing with --sync-ms " +
                                          formatNumber(std::ceil(nearestMiss * 1000.0 + 1.0))
                                    : std::string("none")) +
                               ")");
  }
  // Depth → colour. librealsense records each stream's extrinsics from the reference stream into the stream
  // (p_stream = T_stream · p_reference), so p_colour = T_colour · T_depth⁻¹ · p_depth. A realsense2_camera record
  // has none of those: its /tf_static tree links the images' optical frames instead.
  Eigen::Isometry3d depthToColor = Eigen::Isometry3d::Identity();
  const auto fromTf = s.frameIds.contains(depthStream) && s.frameIds.contains(colorStream)
                          ? s.tf.between(s.frameIds[depthStream], s.frameIds[colorStream])
                          : std::nullopt;
  if (s.extrinsics.contains(colorStream)) {
    depthToColor =
        s.extrinsics[colorStream] *
        (s.extrinsics.contains(depthStream) ? s.extrinsics[depthStream] : Eigen::Isometry3d::Identity()).inverse();
    summary.extrinsicsFrom = "stream extrinsics (" + colorStream + "/tf)";
  } else if (fromTf) {
    depthToColor = *fromTf;
    summary.extrinsicsFrom = "tf: " + s.frameIds[depthStream] + " → " + s.frameIds[colorStream];
  } else if (!summary.aligned) {
    std::string why = "the recording has no extrinsics for " + colorStream;
    if (!s.tf.parentOf.empty()) {
      why += s.frameIds.contains(depthStream) && s.frameIds.contains(colorStream)
                 ? " and its tf does not link " + s.frameIds[depthStream] + " to " + s.frameIds[colorStream]
                 : " and its images name no tf frame";
    }
    summary.warnings.push_back("depth is not aligned to colour and " + why +
                               ": depth is reprojected with identity extrinsics (colour and depth may be offset)");
  }
  std::sort(s.joints.begin(), s.joints.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  session::SessionWriter writer(session, colorK, overwrite);
  // Pass 2: images, paired as planned; a frame is written when both halves are there.
  std::map<double, BagImage> pendingDepth;
  std::map<double, core::ImageRgb8> pendingColor;
  std::set<double> wantedColor;
  for (const auto& [d, c] : pairOfDepth) {
    wantedColor.insert(c);
  }
  std::size_t pairIndex = 0;
  const auto emit = [&](const BagImage& depth, const core::ImageRgb8& color) {
    const std::size_t k = pairIndex++;
    if (k % static_cast<std::size_t>(std::max(1, options.every)) != 0 ||
        (options.maxFrames > 0 && summary.frames >= static_cast<std::size_t>(options.maxFrames))) {
      return;
    }
    if (depth.width != depthK.width || depth.height != depthK.height || color.width != colorK.width ||
        color.height != colorK.height) {
      throw core::InputError(file, "an image's size differs from its CameraInfo (" + std::to_string(depth.width) +
                                       " x " + std::to_string(depth.height) + " depth, " + std::to_string(color.width) +
                                       " x " + std::to_string(color.height) + " colour)");
    }
    const std::vector<double> metres = depthMetres(depth, summary.depthUnits, file);
    session::Frame frame;
    frame.info.index = static_cast<int>(summary.frames);
    frame.info.stamp = depth.stamp - (s.stamps[depthStream].empty() ? 0.0 : s.stamps[depthStream].front());
    frame.color = color;
    frame.depth = core::ImageU16(colorK.width, colorK.height, 1, 0);
    for (int v = 0; v < depthK.height; ++v) {
      for (int u = 0; u < depthK.width; ++u) {
        const double z = metres[static_cast<std::size_t>(v) * depthK.width + u];
        if (!std::isfinite(z)) {
          continue;
        }
        const double raw = std::round(z / colorK.depthScale);
        if (summary.aligned) {
          if (raw >= 1.0 && raw <= 65535.0) {
            frame.depth.at(u, v) = static_cast<std::uint16_t>(raw);
          }
          continue;
        }
        // Unaligned: the depth pixel's footprint (its corners at its depth) projected into the
        // colour camera, every colour pixel inside it taking the depth (the nearer surface wins),
        // as librealsense's align does: no holes where colour pixels are finer than depth's.
        // The footprint's four corners (the extrinsics may rotate it), and the colour pixels within their box.
        Eigen::Vector2d low(std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity());
        Eigen::Vector2d high = -low;
        bool behind = false;
        for (const auto& [du, dv] :
             {std::pair{-0.5, -0.5}, std::pair{0.5, -0.5}, std::pair{-0.5, 0.5}, std::pair{0.5, 0.5}}) {
          const Eigen::Vector3d corner = depthToColor * (depthK.ray(u + du, v + dv) * z);
          behind = behind || corner.z() <= 0.0;
          const Eigen::Vector2d c = colorK.project(corner);
          low = low.cwiseMin(c);
          high = high.cwiseMax(c);
        }
        if (behind) {
          continue;
        }
        const double cz = (depthToColor * (depthK.ray(u, v) * z)).z();
        const double craw = std::round(cz / colorK.depthScale);
        if (!(craw >= 1.0 && craw <= 65535.0)) {
          continue;
        }
        const auto value = static_cast<std::uint16_t>(craw);
        // The colour pixels whose centres lie in the footprint's box.
        const auto [u0, u1] = pixelSpan(low.x(), high.x(), colorK.width);
        const auto [v0, v1] = pixelSpan(low.y(), high.y(), colorK.height);
        for (int cv = v0; cv <= v1; ++cv) {
          for (int cu = u0; cu <= u1; ++cu) {
            std::uint16_t& out = frame.depth.at(cu, cv);
            out = out == 0 ? value : std::min(out, value);
          }
        }
      }
    }
    // The arm's joints nearest in time give the pose.
    const auto [near, gap] =
        nearestTo(s.joints.begin(), s.joints.end(), depth.stamp, [](const auto& j) { return j.first; });
    const std::optional<robot::JointVector> q =
        near != s.joints.end() ? std::optional<robot::JointVector>(near->second) : std::nullopt;
    if (q && gap <= options.jointTolerance) {
      std::array<double, 7> joints{};
      for (int k2 = 0; k2 < robot::kJoints; ++k2) {
        joints[static_cast<std::size_t>(k2)] = (*q)[k2];
      }
      frame.info.joints = joints;
      frame.reportedPose = robot::cameraPose(robot::SawyerModel{}, *q, options.mount);
      ++summary.withPose;
    }
    writer.add(frame);
    ++summary.frames;
  };
  BagVisitor images;
  images.image = [&](const BagImage& image) {
    const std::string stream = streamOf(image.topic);
    if (stream == depthStream && pairOfDepth.contains(image.stamp)) {
      const double c = pairOfDepth[image.stamp];
      if (const auto it = pendingColor.find(c); it != pendingColor.end()) {
        emit(image, it->second);
      } else {
        pendingDepth.emplace(image.stamp, image);
      }
    } else if (stream == colorStream && wantedColor.contains(image.stamp)) {
      core::ImageRgb8 color = colorImage(image, file);
      for (auto it = pendingDepth.begin(); it != pendingDepth.end();) {
        if (pairOfDepth[it->first] == image.stamp) {
          emit(it->second, color);
          it = pendingDepth.erase(it);
        } else {
          ++it;
        }
      }
      pendingColor[image.stamp] = std::move(color);  // another depth image may pair with it later
      while (pendingColor.size() > 8) {
        pendingColor.erase(pendingColor.begin());
      }
    }
  };
  try {
    readBag(file, images);
  } catch (const RosError& e) {
    throw bagError(file, e);
  }
  writer.finish({{"source", "realsense-bag"},
                 {"bag", file},
                 {"depth_topic", depthStream},
                 {"color_topic", colorStream},
                 {"depth_units", summary.depthUnits},
                 {"aligned", summary.aligned},
                 {"poses", summary.withPose > 0 ? "from the arm's joint states" : "none (a single-view sequence)"}});
  return summary;
}

}  // namespace pomeseg::rosbridge
