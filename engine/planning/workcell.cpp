#include "engine/planning/workcell.h"

#include "engine/core/error.h"
#include "engine/io/json_file.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <numbers>
#include <set>

namespace pomeseg::planning {
namespace {

using nlohmann::json;

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kLargest = 1000.0;  ///< m: anything farther is a typo, not a workcell

class Entry {
 public:
  Entry(const json& j, std::string where, const std::string& source)
      : j_(j), where_(std::move(where)), source_(source) {
    if (!j_.is_object()) {
      fail("must be an object");
    }
  }
  [[noreturn]] void fail(const std::string& why) const { throw core::InputError(source_, where_ + " " + why); }
  [[nodiscard]] bool has(const char* key) const { return j_.contains(key); }
  Eigen::Vector3d vector(const char* key, bool positive = false) {
    seen_.insert(key);
    const auto it = j_.find(key);
    if (it == j_.end() || !it->is_array() || it->size() != 3) {
      fail(std::string("needs '") + key + "': [x, y, z]");
    }
    Eigen::Vector3d v;
    for (int k = 0; k < 3; ++k) {
      const auto& n = (*it)[static_cast<std::size_t>(k)];
      if (!n.is_number() || !std::isfinite(n.get<double>()) || std::abs(n.get<double>()) > kLargest ||
          (positive && !(n.get<double>() > 0.0))) {
        fail(std::string("'") + key + "' must hold " + (positive ? "positive " : "") + "finite metres");
      }
      v[k] = n.get<double>();
    }
    return v;
  }
  double number(const char* key, bool positive) {
    seen_.insert(key);
    const auto it = j_.find(key);
    if (it == j_.end() || !it->is_number() || !std::isfinite(it->get<double>()) ||
        std::abs(it->get<double>()) > kLargest || (positive && !(it->get<double>() > 0.0))) {
      fail(std::string("needs '") + key + "' as " + (positive ? "a positive" : "a finite") + " number (m)");
    }
    return it->get<double>();
  }
  void allow(const char* key) { seen_.insert(key); }
  void finish() const {
    for (const auto& [key, value] : j_.items()) {
      if (seen_.count(key) == 0) {
        fail("has an unknown key '" + key + "'");
      }
    }
  }

 private:
  const json& j_;
  std::string where_;
  const std::string& source_;
  std::set<std::string> seen_;
};

}  // namespace

PlanningScene workcellFromJson(const json& j, const std::string& source) {
  Entry top(j, "the workcell", source);
  top.allow("format");
  top.allow("version");
  top.allow("description");
  if (!j.contains("format") || j["format"] != kWorkcellFormat) {
    top.fail(std::string("is not a workcell file (needs \"format\": \"") + kWorkcellFormat + "\")");
  }
  if (!j.contains("version") || !j["version"].is_number_integer() || j["version"].get<std::int64_t>() < 1 ||
      j["version"].get<std::int64_t>() > kWorkcellVersion) {
    top.fail("has version " + (j.contains("version") ? j["version"].dump() : std::string("none")) +
             " (this pomeseg reads 1 to " + std::to_string(kWorkcellVersion) + ")");
  }
  PlanningScene scene;
  scene.floorZ = top.number("floor_z", false);
  top.allow("obstacles");
  if (!j.contains("obstacles") || !j["obstacles"].is_array()) {
    top.fail("needs an 'obstacles' array (it may be empty)");
  }
  top.finish();
  int index = 0;
  for (const auto& o : j["obstacles"]) {
    Entry e(o, "obstacle " + std::to_string(index++), source);
    e.allow("name");
    const std::string type = o.value("type", std::string());
    e.allow("type");
    if (type == "box") {
      const Eigen::Vector3d centre = e.vector("centre");
      const Eigen::Vector3d size = e.vector("size", true);
      Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
      if (e.has("rpy_deg")) {
        const Eigen::Vector3d rpy = e.vector("rpy_deg") * kDeg;
        rotation = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                    Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                    Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
                       .toRotationMatrix();
      }
      scene.obstacles.push_back(Obstacle::box(centre, size, rotation));
    } else if (type == "cylinder") {
      const Eigen::Vector3d a = e.vector("a");
      const Eigen::Vector3d b = e.vector("b");
      scene.obstacles.push_back(Obstacle::capsule(a, b, e.number("radius", true)));
    } else if (type == "sphere") {
      const Eigen::Vector3d c = e.vector("centre");
      scene.obstacles.push_back(Obstacle::sphere(c, e.number("radius", true)));
    } else {
      e.fail("has type '" + type + "' (box, cylinder or sphere)");
    }
    e.finish();
  }
  return scene;
}

PlanningScene readWorkcell(const std::filesystem::path& path) {
  return workcellFromJson(io::readJsonFile(path), path.string());
}

json workcellToJson(const PlanningScene& scene) {
  json obstacles = json::array();
  for (const auto& o : scene.obstacles) {
    const auto v = [](const Eigen::Vector3d& x) { return json{x.x(), x.y(), x.z()}; };
    switch (o.kind) {
      case Obstacle::Kind::Box: {
        const Eigen::Vector3d ypr = o.pose.linear().eulerAngles(2, 1, 0) / kDeg;
        obstacles.push_back({{"type", "box"},
                             {"centre", v(o.pose.translation())},
                             {"size", v(o.size)},
                             {"rpy_deg", {ypr[2], ypr[1], ypr[0]}}});
        break;
      }
      case Obstacle::Kind::Capsule:
        obstacles.push_back({{"type", "cylinder"}, {"a", v(o.a)}, {"b", v(o.b)}, {"radius", o.radius}});
        break;
      case Obstacle::Kind::Sphere:
        obstacles.push_back({{"type", "sphere"}, {"centre", v(o.a)}, {"radius", o.radius}});
        break;
    }
  }
  return {
      {"format", kWorkcellFormat}, {"version", kWorkcellVersion}, {"floor_z", scene.floorZ}, {"obstacles", obstacles}};
}

}  // namespace pomeseg::planning
