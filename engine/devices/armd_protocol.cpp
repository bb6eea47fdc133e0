#include "engine/devices/armd_protocol.h"

#include "engine/core/error.h"
#include "engine/planning/planner.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <set>

namespace pomeseg::devices {
namespace {

using nlohmann::json;

double number(const json& j, const std::string& field, double lo, double hi) {
  if (!j.is_number()) {
    throw ProtocolError("'" + field + "' must be a number");
  }
  const double v = j.get<double>();
  if (!std::isfinite(v)) {
    throw ProtocolError("'" + field + "' must be finite");
  }
  if (v < lo || v > hi) {
    throw ProtocolError("'" + field + "' must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
                        std::to_string(v));
  }
  return v;
}

template <std::size_t N>
std::array<double, N> numbers(const json& j, const std::string& field, double lo, double hi) {
  if (!j.is_array() || j.size() != N) {
    throw ProtocolError("'" + field + "' must be an array of " + std::to_string(N) + " numbers");
  }
  std::array<double, N> out{};
  for (std::size_t i = 0; i < N; ++i) {
    out[i] = number(j[i], field + "[" + std::to_string(i) + "]", lo, hi);
  }
  return out;
}

void onlyFields(const json& object, const std::set<std::string>& allowed, const std::string& where) {
  for (const auto& [key, value] : object.items()) {
    if (!allowed.count(key)) {
      throw ProtocolError("unknown field '" + key + "' in " + where);
    }
  }
}

core::Pose poseFromJson(const json& j, const std::string& field) {
  if (!j.is_object()) {
    throw ProtocolError("'" + field + "' must be an object with position and orientation");
  }
  onlyFields(j, {"position", "orientation"}, field);
  if (!j.contains("position") || !j.contains("orientation")) {
    throw ProtocolError("'" + field + "' needs position [x, y, z] and orientation [qx, qy, qz, qw]");
  }
  const auto p = numbers<3>(j["position"], field + ".position", -10.0, 10.0);
  const auto q = numbers<4>(j["orientation"], field + ".orientation", -1.001, 1.001);
  Eigen::Quaterniond quaternion(q[3], q[0], q[1], q[2]);
  if (std::abs(quaternion.norm() - 1.0) > 1e-3) {
    throw ProtocolError("'" + field + ".orientation' must be a unit quaternion (norm " +
                        std::to_string(quaternion.norm()) + ")");
  }
  quaternion.normalize();
  core::Pose pose = core::Pose::Identity();
  pose.linear() = quaternion.toRotationMatrix();
  pose.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
  return pose;
}

json poseJson(const core::Pose& pose) {
  const Eigen::Quaterniond q(pose.linear());
  return {{"position", {pose.translation().x(), pose.translation().y(), pose.translation().z()}},
          {"orientation", {q.x(), q.y(), q.z(), q.w()}}};
}

json jointsJson(const robot::JointVector& q) {
  json a = json::array();
  for (int j = 0; j < robot::kJoints; ++j) {
    a.push_back(q[j]);
  }
  return a;
}

robot::JointVector jointsFromJson(const json& j, const std::string& field) {
  const auto values = numbers<robot::kJoints>(j, field, -10.0, 10.0);
  robot::JointVector q;
  for (int k = 0; k < robot::kJoints; ++k) {
    q[k] = values[static_cast<std::size_t>(k)];
  }
  return q;
}

}  // namespace

const char* armdCommandName(ArmdCommand command) {
  switch (command) {
    case ArmdCommand::Ping:
      return "ping";
    case ArmdCommand::GetState:
      return "get_state";
    case ArmdCommand::Move:
      return "move";
    case ArmdCommand::Stop:
      return "stop";
    case ArmdCommand::SetCanopy:
      return "set_canopy";
  }
  return "?";
}

ArmdRequest parseArmdRequest(std::string_view text) {
  if (text.find('\0') != std::string_view::npos) {
    throw ProtocolError("a request must not contain NUL bytes");
  }
  json j;
  try {
    j = json::parse(text.begin(), text.end());
  } catch (const json::exception& e) {
    throw ProtocolError(std::string("not valid JSON: ") + e.what());
  }
  if (!j.is_object()) {
    throw ProtocolError("a request must be a JSON object");
  }
  if (!j.contains("type") || !j["type"].is_string()) {
    throw ProtocolError("a request needs a string field 'type'");
  }
  ArmdRequest r;
  const std::string type = j["type"].get<std::string>();
  std::set<std::string> allowed{"type", "id", "token"};
  if (type == "ping") {
    r.command = ArmdCommand::Ping;
  } else if (type == "get_state") {
    r.command = ArmdCommand::GetState;
  } else if (type == "stop") {
    r.command = ArmdCommand::Stop;
  } else if (type == "move") {
    r.command = ArmdCommand::Move;
    allowed.insert({"camera", "joints", "path", "execute", "planner", "timeout", "speed_scale"});
  } else if (type == "set_canopy") {
    r.command = ArmdCommand::SetCanopy;
    allowed.insert({"voxel", "centres"});
  } else {
    throw ProtocolError("unknown request type '" + type.substr(0, 64) + "'");
  }
  onlyFields(j, allowed, "a " + type + " request");
  if (j.contains("id")) {
    if (!j["id"].is_number_integer()) {
      throw ProtocolError("'id' must be an integer");
    }
    r.id = j["id"].get<std::int64_t>();
  }
  if (j.contains("token")) {
    if (!j["token"].is_string()) {
      throw ProtocolError("'token' must be a string");
    }
    r.token = j["token"].get<std::string>();
  }
  if (r.command == ArmdCommand::Move) {
    const bool camera = j.contains("camera");
    const bool joints = j.contains("joints");
    const bool path = j.contains("path");
    if ((camera ? 1 : 0) + (joints ? 1 : 0) + (path ? 1 : 0) != 1) {
      throw ProtocolError("a move needs exactly one of 'camera', 'joints' and 'path'");
    }
    if (camera) {
      r.move.camera = poseFromJson(j["camera"], "camera");
    } else if (joints) {
      r.move.joints = jointsFromJson(j["joints"], "joints");
    } else {
      const json& waypoints = j["path"];
      if (!waypoints.is_array() || waypoints.size() < 2 || waypoints.size() > kArmdMaxPathPoints) {
        throw ProtocolError("'path' must be an array of 2.." + std::to_string(kArmdMaxPathPoints) + " joint vectors");
      }
      for (std::size_t i = 0; i < waypoints.size(); ++i) {
        r.move.path.push_back(jointsFromJson(waypoints[i], "path[" + std::to_string(i) + "]"));
      }
    }
    if (j.contains("execute")) {
      if (!j["execute"].is_boolean()) {
        throw ProtocolError("'execute' must be true or false");
      }
      r.move.execute = j["execute"].get<bool>();
    }
    if (j.contains("planner")) {
      if (!j["planner"].is_string()) {
        throw ProtocolError("'planner' must be a string");
      }
      r.move.planner = j["planner"].get<std::string>();
      const auto& names = planning::plannerNames();
      if (std::find(names.begin(), names.end(), r.move.planner) == names.end()) {
        throw ProtocolError("unknown planner '" + r.move.planner.substr(0, 64) + "'");
      }
    }
    if (j.contains("timeout")) {
      r.move.timeout = number(j["timeout"], "timeout", 1e-3, 60.0);
    }
    if (j.contains("speed_scale")) {
      r.move.speedScale = number(j["speed_scale"], "speed_scale", 1e-3, 1.0);
    }
  }
  if (r.command == ArmdCommand::SetCanopy) {
    if (!j.contains("voxel") || !j.contains("centres")) {
      throw ProtocolError("set_canopy needs 'voxel' and 'centres'");
    }
    r.voxel = number(j["voxel"], "voxel", 0.005, 0.5);
    const json& centres = j["centres"];
    if (!centres.is_array()) {
      throw ProtocolError("'centres' must be an array of [x, y, z]");
    }
    if (centres.size() > 500000) {
      throw ProtocolError("'centres' has more than 500000 voxels");
    }
    r.canopy.reserve(centres.size());
    for (std::size_t i = 0; i < centres.size(); ++i) {
      const auto c = numbers<3>(centres[i], "centres[" + std::to_string(i) + "]", -10.0, 10.0);
      r.canopy.emplace_back(static_cast<float>(c[0]), static_cast<float>(c[1]), static_cast<float>(c[2]));
    }
  }
  return r;
}

json armdRequestJson(const ArmdRequest& r) {
  json j{{"type", armdCommandName(r.command)}};
  if (r.id) {
    j["id"] = *r.id;
  }
  if (!r.token.empty()) {
    j["token"] = r.token;
  }
  if (r.command == ArmdCommand::Move) {
    if (r.move.camera) {
      j["camera"] = poseJson(*r.move.camera);
    }
    if (r.move.joints) {
      j["joints"] = jointsJson(*r.move.joints);
    }
    if (!r.move.path.empty()) {
      json path = json::array();
      for (const auto& q : r.move.path) {
        path.push_back(jointsJson(q));
      }
      j["path"] = std::move(path);
    }
    if (!r.move.execute) {
      j["execute"] = false;
    }
    j["planner"] = r.move.planner;
    j["timeout"] = r.move.timeout;
    j["speed_scale"] = r.move.speedScale;
  }
  if (r.command == ArmdCommand::SetCanopy) {
    j["voxel"] = r.voxel;
    json centres = json::array();
    for (const auto& c : r.canopy) {
      centres.push_back({c.x(), c.y(), c.z()});
    }
    j["centres"] = std::move(centres);
  }
  return j;
}

json armStateJson(const ArmState& s) {
  return {
      {"joints", jointsJson(s.joints)}, {"camera", poseJson(s.camera)}, {"moving", s.moving}, {"backend", s.backend}};
}

ArmState armStateFromJson(const json& j) {
  try {
    ArmState s;
    s.joints = jointsFromJson(j.at("joints"), "joints");
    s.camera = poseFromJson(j.at("camera"), "camera");
    s.moving = j.at("moving").get<bool>();
    s.backend = j.at("backend").get<std::string>();
    return s;
  } catch (const json::exception& e) {
    throw ProtocolError(std::string("malformed state reply: ") + e.what());
  }
}

json moveResultJson(const MoveResult& r) {
  json attempts = json::array();
  for (const auto& a : r.attempts) {
    attempts.push_back({{"planner", a.planner},
                        {"success", a.success},
                        {"cancelled", a.cancelled},
                        {"seconds", a.seconds},
                        {"reason", a.reason}});
  }
  json path = json::array();
  for (std::size_t i = 0; i < r.path.size() && i < kArmdMaxPathPoints; ++i) {
    path.push_back(jointsJson(r.path[i]));
  }
  return {{"stage", r.stage},
          {"path", std::move(path)},
          {"reason", r.reason},
          {"planner", r.planner},
          {"attempts", attempts},
          {"timings",
           {{"ik_ms", r.ikMs}, {"plan_ms", r.planMs}, {"timing_ms", r.timingMs}, {"execute_s", r.executeSeconds}}},
          {"trajectory_s", r.trajectoryDuration},
          {"trajectory_points", r.trajectoryPoints},
          {"final_joints", jointsJson(r.finalJoints)}};
}

MoveResult moveResultFromJson(const json& j) {
  try {
    MoveResult r;
    r.success = j.at("ok").get<bool>();
    r.stage = j.value("stage", std::string());
    r.reason = j.value("reason", j.value("error", std::string()));
    r.planner = j.value("planner", std::string());
    if (j.contains("attempts")) {
      for (const auto& a : j["attempts"]) {
        r.attempts.push_back({a.at("planner").get<std::string>(), a.at("success").get<bool>(),
                              a.at("cancelled").get<bool>(), a.at("seconds").get<double>(),
                              a.at("reason").get<std::string>()});
      }
    }
    if (j.contains("timings")) {
      const auto& t = j["timings"];
      r.ikMs = t.value("ik_ms", 0.0);
      r.planMs = t.value("plan_ms", 0.0);
      r.timingMs = t.value("timing_ms", 0.0);
      r.executeSeconds = t.value("execute_s", 0.0);
    }
    r.trajectoryDuration = j.value("trajectory_s", 0.0);
    r.trajectoryPoints = j.value("trajectory_points", std::size_t{0});
    if (j.contains("path") && j["path"].is_array()) {
      for (const auto& q : j["path"]) {
        r.path.push_back(jointsFromJson(q, "path"));
      }
    }
    if (j.contains("final_joints")) {
      r.finalJoints = jointsFromJson(j["final_joints"], "final_joints");
    }
    return r;
  } catch (const json::exception& e) {
    throw ProtocolError(std::string("malformed move reply: ") + e.what());
  }
}

FrameStatus readArmdMessage(const TcpSocket& socket, std::string& out, std::size_t maxBytes,
                            std::chrono::milliseconds idle, std::chrono::milliseconds messageTimeout) {
  const IoStatus ready = socket.waitReadable(idle);
  if (ready == IoStatus::Timeout) {
    return FrameStatus::IdleTimeout;
  }
  if (ready != IoStatus::Ok) {
    return FrameStatus::Error;
  }
  const auto deadline = std::chrono::steady_clock::now() + messageTimeout;
  std::array<unsigned char, 4> header{};
  IoStatus s = socket.readExact(reinterpret_cast<char*>(header.data()), header.size(), deadline);
  if (s == IoStatus::Closed) {
    return FrameStatus::Closed;
  }
  if (s == IoStatus::Timeout) {
    return FrameStatus::Truncated;
  }
  if (s != IoStatus::Ok) {
    return FrameStatus::Error;
  }
  const std::uint32_t length = (static_cast<std::uint32_t>(header[0]) << 24U) |
                               (static_cast<std::uint32_t>(header[1]) << 16U) |
                               (static_cast<std::uint32_t>(header[2]) << 8U) | static_cast<std::uint32_t>(header[3]);
  if (length > maxBytes) {
    return FrameStatus::TooLarge;
  }
  out.assign(length, '\0');
  s = socket.readExact(out.data(), length, deadline);
  if (s == IoStatus::Ok) {
    return FrameStatus::Ok;
  }
  return s == IoStatus::Timeout || s == IoStatus::Closed ? FrameStatus::Truncated : FrameStatus::Error;
}

bool writeArmdMessage(const TcpSocket& socket, const std::string& json, std::chrono::milliseconds timeout) {
  const auto length = static_cast<std::uint32_t>(json.size());
  const std::array<char, 4> header{static_cast<char>(length >> 24U), static_cast<char>(length >> 16U),
                                   static_cast<char>(length >> 8U), static_cast<char>(length)};
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  return socket.writeAll(header.data(), header.size(), deadline) == IoStatus::Ok &&
         socket.writeAll(json.data(), json.size(), deadline) == IoStatus::Ok;
}

ArmdEndpoint ArmdEndpoint::parse(const std::string& text, const std::string& subject) {
  const auto colon = text.rfind(':');
  if (colon == std::string::npos) {
    throw core::InputError(subject, "expected HOST:PORT, got '" + text + "'");
  }
  ArmdEndpoint e;
  if (colon > 0) {
    e.host = text.substr(0, colon);
  }
  const std::string port = text.substr(colon + 1);
  if (port.empty() || port.size() > 5 ||
      !std::all_of(port.begin(), port.end(), [](char c) { return c >= '0' && c <= '9'; })) {
    throw core::InputError(subject, "the port must be a number 0..65535, got '" + port + "'");
  }
  e.port = std::stoi(port);
  if (e.port > 65535) {
    throw core::InputError(subject, "the port must be a number 0..65535, got '" + port + "'");
  }
  return e;
}

std::string readTokenFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    throw core::InputError(path, "cannot read the token file");
  }
  std::string line;
  std::getline(in, line);
  const auto first = line.find_first_not_of(" \t\r\n");
  const auto last = line.find_last_not_of(" \t\r\n");
  if (first == std::string::npos) {
    throw core::InputError(path, "the token file is empty");
  }
  return line.substr(first, last - first + 1);
}

}  // namespace pomeseg::devices
