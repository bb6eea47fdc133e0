/// @brief ROS 1 client and server for joint trajectories, behind plain C++17 types (ROS 1's generated messages do not
/// compile as C++20).
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace pomeseg::rosbridge {

/// Thrown for a missing master, topic or action server, with what is missing in the text.
class RosError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct RosImage {
  std::string topic;
  double stamp = 0.0;  ///< s (header stamp)
  int width = 0;
  int height = 0;
  std::string encoding;  ///< "16UC1", "mono16", "32FC1", "rgb8", "bgr8", …
  std::uint32_t step = 0;
  bool bigEndian = false;
  std::vector<std::uint8_t> data;
  std::string frameId;  ///< header.frame_id (the tf frame of the optical centre); may be empty
};

struct RosCameraInfo {
  std::string topic;
  int width = 0;
  int height = 0;
  std::array<double, 9> k{};  ///< row-major intrinsic matrix
  std::string distortionModel;
  std::vector<double> distortion;
};

/// Topics of an RGB-D camera (realsense2_camera's names with align_depth on).
struct ImageTopics {
  std::string color = "/camera/color/image_raw";
  std::string depth = "/camera/aligned_depth_to_color/image_raw";
  std::string info = "/camera/color/camera_info";
};

/// Subscribes to colour, depth and CameraInfo and pairs colour with depth by stamp.
/// Threading: any thread; images arrive on ROS's spinner threads and are buffered (newest 10).
class ImageStreams {
 public:
  explicit ImageStreams(ImageTopics topics);
  ~ImageStreams();
  ImageStreams(const ImageStreams&) = delete;
  ImageStreams& operator=(const ImageStreams&) = delete;
  /// The latest CameraInfo, waiting up to `timeoutSeconds`; false when none came.
  bool cameraInfo(double timeoutSeconds, RosCameraInfo& info) const;
  enum class Pair { Ok, NoColor, NoDepth, OutOfSync, Stopped };
  /// The newest colour / depth pair within `tolerance` s not returned before and with a depth
  /// stamp of at least `notBefore` (ROS time, s: frames taken after the arm stopped), waiting up
  /// to `timeoutSeconds`. On OutOfSync, `gap` is the smallest stamp difference seen (s).
  Pair next(double timeoutSeconds, double tolerance, double notBefore, const std::function<bool()>& stop,
            RosImage& color, RosImage& depth, double& gap);
  [[nodiscard]] const ImageTopics& topics() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Publishes colour, depth and CameraInfo (a simulated camera behind ROS).
class ImagePublisher {
 public:
  explicit ImagePublisher(ImageTopics topics);
  ~ImagePublisher();
  ImagePublisher(const ImagePublisher&) = delete;
  ImagePublisher& operator=(const ImagePublisher&) = delete;
  void publish(const RosImage& color, const RosImage& depth, const RosCameraInfo* info);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

struct TrajectoryPointData {
  std::vector<double> positions;
  std::vector<double> velocities;     ///< empty: unknown
  std::vector<double> accelerations;  ///< empty: unknown
  double time = 0.0;                  ///< s from the start (time_from_start)
};

struct TrajectoryData {
  std::vector<std::string> jointNames;
  std::vector<TrajectoryPointData> points;
};

/// How a FollowJointTrajectory goal ended.
struct GoalOutcome {
  /// ServerLost: the action server's connection dropped mid-goal (its node died); MasterLost: the ROS master stopped
  /// answering mid-goal, and the goal was cancelled over the connections already made.
  enum class State { Succeeded, Preempted, Rejected, Aborted, Lost, TimedOut, ServerLost, MasterLost };
  State state = State::Lost;
  int errorCode = 0;  ///< control_msgs error_code (0 SUCCESSFUL, −1 INVALID_GOAL, …, −5 GOAL_TOLERANCE_VIOLATED)
  std::string errorName;  ///< "PATH_TOLERANCE_VIOLATED", …
  std::string text;       ///< the controller's error_string or status text
  std::size_t feedbacks = 0;
};

/// A number for messages: up to 4 significant digits, no trailing zeros ("1", "2.5", "512.3").
[[nodiscard]] std::string formatNumber(double value);

/// The name of a control_msgs error code ("PATH_TOLERANCE_VIOLATED"), or "error <n>".
[[nodiscard]] std::string errorCodeName(int code);

/// Initialises roscpp for this process once (the first call names the node) and spins on two
/// background threads; throws RosError naming the master (ROS_MASTER_URI) when it does not
/// answer within `timeoutSeconds`. Safe from any thread.
void connectToRos(const std::string& nodeName, double timeoutSeconds);
[[nodiscard]] std::string masterUri();
[[nodiscard]] bool masterReachable();
/// ROS time now (s; the wall clock unless /use_sim_time).
[[nodiscard]] double rosNow();

/// The positions of the `wanted` joints from a joint state's `names` / `positions` (any order,
/// other joints ignored); false when one is missing or not finite.
bool positionsOf(const std::vector<std::string>& names, const std::vector<double>& positions,
                 const std::vector<std::string>& wanted, std::vector<double>& out);

/// The latest positions of some joints from a sensor_msgs/JointState topic (messages lacking one
/// of the joints — another arm's, the head's — are ignored).
/// Threading: latest() from any thread; updates arrive on ROS's spinner threads.
class JointStateListener {
 public:
  JointStateListener(const std::string& topic, std::vector<std::string> joints);
  ~JointStateListener();
  JointStateListener(const JointStateListener&) = delete;
  JointStateListener& operator=(const JointStateListener&) = delete;
  /// The positions of the joints (in the constructor's order) and their age in seconds; false
  /// when none came yet.
  bool latest(std::vector<double>& positions, double& ageSeconds) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Subscribes to joint states and talks to a FollowJointTrajectory action server.
/// Threading: latestJoints() from any thread; follow() from one thread at a time.
class TrajectoryClient {
 public:
  /// Waits (up to `timeoutSeconds`) for a joint state carrying every name of `joints` and for the
  /// action server; throws RosError naming the topic or action otherwise.
  TrajectoryClient(const std::string& jointStatesTopic, const std::string& actionName, std::vector<std::string> joints,
                   double timeoutSeconds);
  ~TrajectoryClient();
  TrajectoryClient(const TrajectoryClient&) = delete;
  TrajectoryClient& operator=(const TrajectoryClient&) = delete;

  /// The latest positions of `joints` (in that order) and their age in seconds; false when none came.
  bool latestJoints(std::vector<double>& positions, double& ageSeconds) const;
  [[nodiscard]] bool serverConnected() const;
  /// Sends the goal (header stamp 0: now) and waits for its end; `stopRequested` is polled every
  /// 20 ms and cancels the goal; after `timeoutSeconds` the goal is cancelled and TimedOut. The
  /// server's connection is checked every 20 ms (ServerLost) and the master every 250 ms
  /// (MasterLost: the goal is cancelled, and the cancel's answer awaited for up to 1 s).
  GoalOutcome follow(const TrajectoryData& trajectory, double timeoutSeconds,
                     const std::function<bool()>& stopRequested);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// A FollowJointTrajectory action server and a joint state publisher (a simulated arm behind
/// ROS). `execute` runs on the server's thread for each goal: it gets the goal, a function that
/// says whether a cancel arrived, and one to publish feedback (actual positions).
/// Threading: publishJointStates() from any thread.
class TrajectoryServer {
 public:
  using Execute = std::function<GoalOutcome(const TrajectoryData& goal, const std::function<bool()>& preempted,
                                            const std::function<void(const std::vector<double>&)>& feedback)>;
  TrajectoryServer(const std::string& jointStatesTopic, const std::string& actionName, std::vector<std::string> joints,
                   Execute execute);
  ~TrajectoryServer();
  TrajectoryServer(const TrajectoryServer&) = delete;
  TrajectoryServer& operator=(const TrajectoryServer&) = delete;
  void publishJointStates(const std::vector<double>& positions, const std::vector<double>& velocities);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pomeseg::rosbridge
