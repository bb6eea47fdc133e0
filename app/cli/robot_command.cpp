// pomeseg-cli robot fk|ik: the Sawyer's forward and inverse kinematics.
#include "app/cli/cli_output.h"
#include "app/cli/commands.h"
#include "engine/core/error.h"
#include "engine/core/pose.h"
#include "engine/robot/inverse_kinematics.h"
#include "engine/robot/kinematics.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

namespace pomeseg::cli {
namespace {

struct RobotOptions {
  std::vector<double> joints;
  std::string pose;
  std::string frame = "hand";
  std::vector<double> seed;
  bool json = false;
};

robot::JointVector jointVector(const std::vector<double>& values, const char* what) {
  if (values.size() != robot::kJoints) {
    throw core::InputError(what, "needs 7 joint angles (rad), got " + std::to_string(values.size()));
  }
  robot::JointVector q;
  for (int i = 0; i < robot::kJoints; ++i) {
    if (!std::isfinite(values[static_cast<std::size_t>(i)])) {
      throw core::InputError(std::string(what) + " " + robot::SawyerModel::jointNames()[static_cast<std::size_t>(i)],
                             "is not a finite number");
    }
    q[i] = values[static_cast<std::size_t>(i)];
  }
  return q;
}

nlohmann::json poseJson(const Eigen::Isometry3d& pose) {
  const auto tum = core::toTum(pose);
  nlohmann::json rotation = nlohmann::json::array();
  for (int r = 0; r < 3; ++r) {
    rotation.push_back({pose.linear()(r, 0), pose.linear()(r, 1), pose.linear()(r, 2)});
  }
  return {{"position", {tum[0], tum[1], tum[2]}},
          {"quaternion", {tum[3], tum[4], tum[5], tum[6]}},
          {"rotation", rotation},
          {"z_axis", {pose.linear()(0, 2), pose.linear()(1, 2), pose.linear()(2, 2)}}};
}

void printPose(const Eigen::Isometry3d& pose) {
  const auto t = core::toTum(pose);
  const Eigen::Vector3d z = pose.linear().col(2);
  std::printf("position:    %.4f %.4f %.4f m\n", t[0], t[1], t[2]);
  std::printf("quaternion:  %.6f %.6f %.6f %.6f (qx qy qz qw)\n", t[3], t[4], t[5], t[6]);
  std::printf("z axis:      %.4f %.4f %.4f\n", z.x(), z.y(), z.z());
  std::printf("tum:         %.6f %.6f %.6f %.6f %.6f %.6f %.6f\n", t[0], t[1], t[2], t[3], t[4], t[5], t[6]);
}

Eigen::Isometry3d toolFrame(const std::string& frame) {
  if (frame == "hand") {
    return Eigen::Isometry3d::Identity();
  }
  if (frame == "camera") {
    return robot::CameraMount{}.handToCamera;
  }
  throw core::InputError("--frame", "must be 'hand' or 'camera', not '" + frame + "'");
}

}  // namespace

void addRobotCommand(CLI::App& app, CommandAction& action) {
  auto options = std::make_shared<RobotOptions>();
  CLI::App* robotCmd = app.add_subcommand("robot", "Sawyer kinematics: forward (fk) and inverse (ik)");
  robotCmd->require_subcommand(1);

  CLI::App* fk =
      robotCmd->add_subcommand("fk", "Print the right_hand (or camera) pose in base for 7 joint angles (rad)");
  fk->add_option("Q", options->joints, "right_j0 .. right_j6 in radians")->expected(robot::kJoints)->required();
  fk->add_option("--frame", options->frame, "hand (right_hand) or camera (the SR300 optical frame)")
      ->capture_default_str();
  fk->add_flag("--json", options->json, "Print one JSON object");
  fk->callback([options, &action] {
    action = [options] {
      const robot::SawyerModel model;
      const robot::JointVector q = jointVector(options->joints, "joint angles");
      const Eigen::Isometry3d pose = robot::handPose(model, q) * toolFrame(options->frame);
      const auto violation = model.limitViolation(q);
      if (options->json) {
        nlohmann::json out = poseJson(pose);
        out["frame"] = "base";
        out["link"] = options->frame == "hand" ? "right_hand" : "camera";
        out["joints"] = options->joints;
        out["within_limits"] = !violation.has_value();
        printJsonLine(out);
      } else {
        printPose(pose);
      }
      if (violation) {
        printWarning(*violation);
      }
      return 0;
    };
  });

  CLI::App* ik = robotCmd->add_subcommand("ik", "Joint angles that put the hand (or camera) at a pose in base");
  ik->add_option("--pose", options->pose, "Target \"tx ty tz qx qy qz qw\" in base")->required();
  ik->add_option("--frame", options->frame, "hand or camera")->capture_default_str();
  ik->add_option("--seed", options->seed, "7 joint angles to start from (default: neutral)")->expected(robot::kJoints);
  ik->add_flag("--json", options->json, "Print one JSON object");
  ik->callback([options, &action] {
    action = [options] {
      const robot::SawyerModel model;
      const auto target = core::parseTum(options->pose);
      if (!target) {
        throw core::InputError(
            "--pose",
            "expected 7 finite numbers \"tx ty tz qx qy qz qw\" with a unit quaternion, got '" + options->pose + "'");
      }
      std::vector<robot::JointVector> seeds;
      if (!options->seed.empty()) {
        seeds.push_back(jointVector(options->seed, "--seed"));
      }
      const robot::IkResult result = robot::solveIk(model, *target, toolFrame(options->frame), seeds);
      if (!result.success) {
        throw core::InputError("--pose", result.reason);
      }
      if (options->json) {
        printJsonLine({{"success", true},
                       {"joints", std::vector<double>(result.q.data(), result.q.data() + robot::kJoints)},
                       {"position_error", result.positionError},
                       {"orientation_error", result.orientationError},
                       {"seeds_tried", result.seedsTried}});
      } else {
        std::printf("joints:      ");
        for (int i = 0; i < robot::kJoints; ++i) {
          std::printf("%.6f ", result.q[i]);
        }
        std::printf("(rad)\nerror:       %.3f mm, %.4f deg\n", result.positionError * 1000.0,
                    result.orientationError * 180.0 / M_PI);
      }
      return 0;
    };
  });
}

}  // namespace pomeseg::cli
