// Compiled as C++17: ROS 1's generated message headers use std::allocator<void>::rebind.
#include "engine/rosbridge/ros_client.h"

#include "engine/rosbridge/ros_messages.h"

#include <actionlib/client/simple_action_client.h>
#include <actionlib/server/simple_action_server.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <control_msgs/FollowJointTrajectoryAction.h>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <mutex>
#include <optional>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/JointState.h>
#include <thread>

namespace pomeseg::rosbridge {
namespace {

using Action = control_msgs::FollowJointTrajectoryAction;
using Result = control_msgs::FollowJointTrajectoryResult;
using Clock = std::chrono::steady_clock;

std::mutex& initMutex() {
  static std::mutex m;
  return m;
}

trajectory_msgs::JointTrajectory toMessage(const TrajectoryData& t) {
  trajectory_msgs::JointTrajectory m;
  m.header.stamp = ros::Time(0);
  m.joint_names = t.jointNames;
  for (const auto& p : t.points) {
    trajectory_msgs::JointTrajectoryPoint point;
    point.positions = p.positions;
    point.velocities = p.velocities;
    point.accelerations = p.accelerations;
    point.time_from_start = ros::Duration(p.time);
    m.points.push_back(point);
  }
  return m;
}

TrajectoryData fromMessage(const trajectory_msgs::JointTrajectory& m) {
  TrajectoryData t;
  t.jointNames = m.joint_names;
  for (const auto& p : m.points) {
    t.points.push_back({p.positions, p.velocities, p.accelerations, p.time_from_start.toSec()});
  }
  return t;
}

}  // namespace

std::string errorCodeName(int code) {
  switch (code) {
    case Result::SUCCESSFUL:
      return "SUCCESSFUL";
    case Result::INVALID_GOAL:
      return "INVALID_GOAL";
    case Result::INVALID_JOINTS:
      return "INVALID_JOINTS";
    case Result::OLD_HEADER_TIMESTAMP:
      return "OLD_HEADER_TIMESTAMP";
    case Result::PATH_TOLERANCE_VIOLATED:
      return "PATH_TOLERANCE_VIOLATED";
    case Result::GOAL_TOLERANCE_VIOLATED:
      return "GOAL_TOLERANCE_VIOLATED";
    default:
      return "error " + std::to_string(code);
  }
}

std::string masterUri() {
  const char* env = std::getenv("ROS_MASTER_URI");
  return ros::isInitialized() ? ros::master::getURI() : (env != nullptr ? env : "http://localhost:11311");
}

bool masterReachable() {
  return ros::isInitialized() && ros::master::check();
}

double rosNow() {
  return ros::isInitialized() ? ros::Time::now().toSec() : 0.0;
}

void connectToRos(const std::string& nodeName, double timeoutSeconds) {
  const std::lock_guard<std::mutex> lock(initMutex());
  if (!ros::isInitialized()) {
    ros::M_string remappings;
    ros::init(remappings, nodeName, ros::init_options::NoSigintHandler | ros::init_options::AnonymousName);
    ros::master::setRetryTimeout(ros::WallDuration(0.5));
  }
  const auto deadline = Clock::now() + std::chrono::duration<double>(timeoutSeconds);
  while (!ros::master::check()) {
    if (Clock::now() >= deadline) {
      throw RosError("ROS master " + ros::master::getURI() + " does not answer within " + formatNumber(timeoutSeconds) +
                     " s (is roscore running? check ROS_MASTER_URI and ROS_IP)");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  static std::unique_ptr<ros::AsyncSpinner> spinner;
  if (!spinner) {
    ros::start();
    spinner = std::make_unique<ros::AsyncSpinner>(2);
    spinner->start();
  }
}

struct JointStateListener::Impl {
  std::vector<std::string> joints;
  std::unique_ptr<ros::NodeHandle> node;
  ros::Subscriber subscriber;
  mutable std::mutex mutex;
  std::vector<double> positions;
  Clock::time_point stamp;

  void onState(const sensor_msgs::JointState::ConstPtr& m) {
    std::vector<double> q;
    if (!positionsOf(m->name, m->position, joints, q)) {
      return;  // another arm's or the head's state, or incomplete
    }
    const std::lock_guard<std::mutex> lock(mutex);
    positions = std::move(q);
    stamp = Clock::now();
  }
};

JointStateListener::JointStateListener(const std::string& topic, std::vector<std::string> joints)
    : impl_(std::make_unique<Impl>()) {
  impl_->joints = std::move(joints);
  impl_->node = std::make_unique<ros::NodeHandle>();
  Impl* impl = impl_.get();
  impl_->subscriber = impl_->node->subscribe<sensor_msgs::JointState>(
      topic, 10, [impl](const sensor_msgs::JointState::ConstPtr& m) { impl->onState(m); });
}

JointStateListener::~JointStateListener() {
  impl_->subscriber.shutdown();
}

bool JointStateListener::latest(std::vector<double>& positions, double& ageSeconds) const {
  const std::lock_guard<std::mutex> lock(impl_->mutex);
  if (impl_->positions.empty()) {
    return false;
  }
  positions = impl_->positions;
  ageSeconds = std::chrono::duration<double>(Clock::now() - impl_->stamp).count();
  return true;
}

struct TrajectoryClient::Impl {
  std::unique_ptr<JointStateListener> joints;
  std::unique_ptr<ros::NodeHandle> node;
  std::unique_ptr<actionlib::SimpleActionClient<Action>> client;
};

TrajectoryClient::TrajectoryClient(const std::string& jointStatesTopic, const std::string& actionName,
                                   std::vector<std::string> joints, double timeoutSeconds)
    : impl_(std::make_unique<Impl>()) {
  impl_->joints = std::make_unique<JointStateListener>(jointStatesTopic, std::move(joints));
  impl_->node = std::make_unique<ros::NodeHandle>();
  impl_->client = std::make_unique<actionlib::SimpleActionClient<Action>>(*impl_->node, actionName, false);
  const auto deadline = Clock::now() + std::chrono::duration<double>(timeoutSeconds);
  for (;;) {
    std::vector<double> q;
    double age = 0.0;
    const bool haveJoints = latestJoints(q, age);
    const bool haveServer = impl_->client->isServerConnected();
    if (haveJoints && haveServer) {
      return;
    }
    if (Clock::now() >= deadline) {
      if (!haveJoints) {
        throw RosError(jointStatesTopic + ": no joint state with the arm's joints within " +
                       formatNumber(timeoutSeconds) + " s (is the robot on and enabled?)");
      }
      throw RosError(actionName + ": no FollowJointTrajectory action server within " + formatNumber(timeoutSeconds) +
                     " s (start intera_interface's joint_trajectory_action_server.py)");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}

TrajectoryClient::~TrajectoryClient() {
  if (impl_->client) {
    const auto state = impl_->client->getState();
    if (state == actionlib::SimpleClientGoalState::ACTIVE || state == actionlib::SimpleClientGoalState::PENDING) {
      impl_->client->cancelGoal();
    }
  }
}

bool TrajectoryClient::latestJoints(std::vector<double>& positions, double& ageSeconds) const {
  return impl_->joints->latest(positions, ageSeconds);
}

bool TrajectoryClient::serverConnected() const {
  return impl_->client->isServerConnected();
}

GoalOutcome TrajectoryClient::follow(const TrajectoryData& trajectory, double timeoutSeconds,
                                     const std::function<bool()>& stopRequested) {
  control_msgs::FollowJointTrajectoryGoal goal;
  goal.trajectory = toMessage(trajectory);
  GoalOutcome outcome;
  std::size_t feedbacks = 0;
  std::mutex feedbackMutex;
  impl_->client->sendGoal(goal, actionlib::SimpleActionClient<Action>::SimpleDoneCallback(),
                          actionlib::SimpleActionClient<Action>::SimpleActiveCallback(),
                          [&](const control_msgs::FollowJointTrajectoryFeedbackConstPtr&) {
                            const std::lock_guard<std::mutex> lock(feedbackMutex);
                            ++feedbacks;
                          });
  const auto started = Clock::now();
  auto masterCheckedAt = started;
  bool cancelled = false;
  const auto lost = [&](GoalOutcome::State state, std::string text) {
    impl_->client->stopTrackingGoal();
    outcome.state = state;
    outcome.text = std::move(text);
    const std::lock_guard<std::mutex> lock(feedbackMutex);
    outcome.feedbacks = feedbacks;
    return outcome;
  };
  while (!impl_->client->waitForResult(ros::Duration(0.02))) {
    const double elapsed = std::chrono::duration<double>(Clock::now() - started).count();
    if (!impl_->client->isServerConnected()) {
      return lost(GoalOutcome::State::ServerLost, "the action server went away mid-move (its node stopped?)");
    }
    if (Clock::now() - masterCheckedAt > std::chrono::milliseconds(250)) {
      masterCheckedAt = Clock::now();
      if (!ros::master::check()) {
        // No master: nothing new can connect (an operator's tools, a restarted driver), so the arm is stopped. The
        // cancel travels over the connection the master set up earlier.
        impl_->client->cancelGoal();
        const bool answered = impl_->client->waitForResult(ros::Duration(1.0));
        return lost(GoalOutcome::State::MasterLost,
                    "the ROS master at " + masterUri() + " stopped answering mid-move (roscore stopped?): " +
                        (answered ? "the goal was cancelled and the arm stopped"
                                  : "the goal was cancelled; the controller did not confirm within 1 s"));
      }
    }
    if (!cancelled && stopRequested && stopRequested()) {
      impl_->client->cancelGoal();
      cancelled = true;
    }
    if (elapsed > timeoutSeconds + (cancelled ? 2.0 : 0.0)) {
      impl_->client->cancelGoal();
      impl_->client->stopTrackingGoal();
      outcome.state = GoalOutcome::State::TimedOut;
      outcome.text = "no result within " + formatNumber(timeoutSeconds) + " s (the goal was cancelled)";
      const std::lock_guard<std::mutex> lock(feedbackMutex);
      outcome.feedbacks = feedbacks;
      return outcome;
    }
  }
  const auto state = impl_->client->getState();
  const auto result = impl_->client->getResult();
  outcome.errorCode = result ? result->error_code : 0;
  outcome.errorName = errorCodeName(outcome.errorCode);
  outcome.text = result && !result->error_string.empty() ? result->error_string : state.getText();
  using S = actionlib::SimpleClientGoalState;
  switch (state.state_) {
    case S::SUCCEEDED:
      outcome.state = GoalOutcome::State::Succeeded;
      break;
    case S::PREEMPTED:
    case S::RECALLED:
      outcome.state = GoalOutcome::State::Preempted;
      break;
    case S::REJECTED:
      outcome.state = GoalOutcome::State::Rejected;
      break;
    case S::ABORTED:
      outcome.state = GoalOutcome::State::Aborted;
      break;
    default:
      outcome.state = GoalOutcome::State::Lost;
      break;
  }
  const std::lock_guard<std::mutex> lock(feedbackMutex);
  outcome.feedbacks = feedbacks;
  return outcome;
}

struct TrajectoryServer::Impl {
  std::vector<std::string> joints;
  std::unique_ptr<ros::NodeHandle> node;
  ros::Publisher publisher;
  std::unique_ptr<actionlib::SimpleActionServer<Action>> server;
  Execute execute;
  std::mutex publishMutex;

  void onGoal(const control_msgs::FollowJointTrajectoryGoalConstPtr& goal) {
    const TrajectoryData data = fromMessage(goal->trajectory);
    const auto preempted = [this] { return server->isPreemptRequested() || !ros::ok(); };
    const auto feedback = [this, &data](const std::vector<double>& actual) {
      control_msgs::FollowJointTrajectoryFeedback f;
      f.header.stamp = ros::Time::now();
      f.joint_names = joints;
      f.actual.positions = actual;
      server->publishFeedback(f);
    };
    const GoalOutcome outcome = execute(data, preempted, feedback);
    Result result;
    result.error_code = outcome.errorCode;
    result.error_string = outcome.text;
    switch (outcome.state) {
      case GoalOutcome::State::Succeeded:
        server->setSucceeded(result);
        break;
      case GoalOutcome::State::Preempted:
        server->setPreempted(result, outcome.text);
        break;
      default:
        server->setAborted(result, outcome.text);
        break;
    }
  }
};

TrajectoryServer::TrajectoryServer(const std::string& jointStatesTopic, const std::string& actionName,
                                   std::vector<std::string> joints, Execute execute)
    : impl_(std::make_unique<Impl>()) {
  impl_->joints = std::move(joints);
  impl_->execute = std::move(execute);
  impl_->node = std::make_unique<ros::NodeHandle>();
  impl_->publisher = impl_->node->advertise<sensor_msgs::JointState>(jointStatesTopic, 10);
  Impl* impl = impl_.get();
  impl_->server = std::make_unique<actionlib::SimpleActionServer<Action>>(
      *impl_->node, actionName, [impl](const control_msgs::FollowJointTrajectoryGoalConstPtr& g) { impl->onGoal(g); },
      false);
  impl_->server->start();
}

TrajectoryServer::~TrajectoryServer() {
  impl_->server->shutdown();
  impl_->publisher.shutdown();
}

void TrajectoryServer::publishJointStates(const std::vector<double>& positions, const std::vector<double>& velocities) {
  sensor_msgs::JointState m;
  m.header.stamp = ros::Time::now();
  m.name = impl_->joints;
  m.position = positions;
  m.velocity = velocities;
  const std::lock_guard<std::mutex> lock(impl_->publishMutex);
  impl_->publisher.publish(m);
}

struct ImageStreams::Impl {
  ImageTopics topics;
  std::unique_ptr<ros::NodeHandle> node;
  ros::Subscriber color, depth, info;
  mutable std::mutex mutex;
  mutable std::condition_variable changed;
  std::deque<RosImage> colors, depths;
  std::optional<RosCameraInfo> cameraInfo;
  double lastReturned = -1.0;  ///< depth stamp of the last pair handed out

  void add(std::deque<RosImage>& queue, RosImage image) {
    {
      const std::lock_guard<std::mutex> lock(mutex);
      queue.push_back(std::move(image));
      while (queue.size() > 10) {
        queue.pop_front();
      }
    }
    changed.notify_all();
  }
};

ImageStreams::ImageStreams(ImageTopics topics) : impl_(std::make_unique<Impl>()) {
  impl_->topics = std::move(topics);
  impl_->node = std::make_unique<ros::NodeHandle>();
  Impl* impl = impl_.get();
  impl_->color = impl_->node->subscribe<sensor_msgs::Image>(
      impl_->topics.color, 3,
      [impl](const sensor_msgs::Image::ConstPtr& m) { impl->add(impl->colors, imageOf(impl->topics.color, *m)); });
  impl_->depth = impl_->node->subscribe<sensor_msgs::Image>(
      impl_->topics.depth, 3,
      [impl](const sensor_msgs::Image::ConstPtr& m) { impl->add(impl->depths, imageOf(impl->topics.depth, *m)); });
  impl_->info = impl_->node->subscribe<sensor_msgs::CameraInfo>(
      impl_->topics.info, 1, [impl](const sensor_msgs::CameraInfo::ConstPtr& m) {
        const RosCameraInfo info = cameraInfoOf(impl->topics.info, *m);
        {
          const std::lock_guard<std::mutex> lock(impl->mutex);
          impl->cameraInfo = info;
        }
        impl->changed.notify_all();
      });
}

ImageStreams::~ImageStreams() {
  impl_->color.shutdown();
  impl_->depth.shutdown();
  impl_->info.shutdown();
}

const ImageTopics& ImageStreams::topics() const {
  return impl_->topics;
}

bool ImageStreams::cameraInfo(double timeoutSeconds, RosCameraInfo& info) const {
  std::unique_lock<std::mutex> lock(impl_->mutex);
  const bool got = impl_->changed.wait_for(lock, std::chrono::duration<double>(timeoutSeconds),
                                           [this] { return impl_->cameraInfo.has_value(); });
  if (got) {
    info = *impl_->cameraInfo;
  }
  return got;
}

ImageStreams::Pair ImageStreams::next(double timeoutSeconds, double tolerance, double notBefore,
                                      const std::function<bool()>& stop, RosImage& color, RosImage& depth,
                                      double& gap) {
  const auto deadline = Clock::now() + std::chrono::duration<double>(timeoutSeconds);
  gap = 1e300;
  std::unique_lock<std::mutex> lock(impl_->mutex);
  for (;;) {
    // The newest depth image (after the last one returned) with a colour image close enough.
    bool freshDepth = false;
    for (auto d = impl_->depths.rbegin(); d != impl_->depths.rend(); ++d) {
      if (d->stamp <= impl_->lastReturned || d->stamp < notBefore) {
        break;
      }
      freshDepth = true;
      for (const auto& c : impl_->colors) {
        const double g = std::abs(c.stamp - d->stamp);
        gap = std::min(gap, g);
        if (g <= tolerance) {
          color = c;
          depth = *d;
          impl_->lastReturned = d->stamp;
          return Pair::Ok;
        }
      }
    }
    if (stop && stop()) {
      return Pair::Stopped;
    }
    if (Clock::now() >= deadline) {
      return impl_->colors.empty() ? Pair::NoColor : !freshDepth ? Pair::NoDepth : Pair::OutOfSync;
    }
    impl_->changed.wait_for(lock, std::chrono::milliseconds(20));
  }
}

struct ImagePublisher::Impl {
  ImageTopics topics;
  std::unique_ptr<ros::NodeHandle> node;
  ros::Publisher color, depth, info;
};

ImagePublisher::ImagePublisher(ImageTopics topics) : impl_(std::make_unique<Impl>()) {
  impl_->topics = std::move(topics);
  impl_->node = std::make_unique<ros::NodeHandle>();
  impl_->color = impl_->node->advertise<sensor_msgs::Image>(impl_->topics.color, 2);
  impl_->depth = impl_->node->advertise<sensor_msgs::Image>(impl_->topics.depth, 2);
  impl_->info = impl_->node->advertise<sensor_msgs::CameraInfo>(impl_->topics.info, 2);
}

ImagePublisher::~ImagePublisher() = default;

void ImagePublisher::publish(const RosImage& color, const RosImage& depth, const RosCameraInfo* info) {
  if (info != nullptr) {
    impl_->info.publish(cameraInfoMessage(*info, color.stamp));
  }
  impl_->color.publish(imageMessage(color));
  impl_->depth.publish(imageMessage(depth));
}

}  // namespace pomeseg::rosbridge
