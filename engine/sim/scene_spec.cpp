#include "engine/sim/scene_spec.h"

#include "engine/core/error.h"
#include "engine/io/json_file.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace pomeseg::sim {
namespace {

using nlohmann::json;

class Reader {
 public:
  Reader(const json& root, std::string source) : root_(root), source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& field, const std::string& reason) const {
    throw core::InputError(source_, "field '" + field + "': " + reason);
  }

  const json* find(const std::string& object, const std::string& key) const {
    const json* parent = &root_;
    if (!object.empty()) {
      const auto it = root_.find(object);
      if (it == root_.end() || it->is_null()) {
        return nullptr;
      }
      if (!it->is_object()) {
        fail(object, "must be an object");
      }
      parent = &*it;
    }
    const auto it = parent->find(key);
    return it == parent->end() ? nullptr : &*it;
  }

  void number(const std::string& object, const std::string& key, double& out, double lo, double hi) const {
    if (const json* v = find(object, key)) {
      const std::string field = object.empty() ? key : object + "." + key;
      if (!v->is_number()) {
        fail(field, "must be a number");
      }
      const double x = v->get<double>();
      if (!std::isfinite(x) || x < lo || x > hi) {
        fail(field, "must be within [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + v->dump());
      }
      out = x;
    }
  }

  void integer(const std::string& object, const std::string& key, int& out, int lo, int hi) const {
    if (const json* v = find(object, key)) {
      const std::string field = object.empty() ? key : object + "." + key;
      if (!v->is_number_integer()) {
        fail(field, "must be an integer");
      }
      const auto x = v->get<long long>();
      if (x < lo || x > hi) {
        fail(field, "must be within [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + v->dump());
      }
      out = static_cast<int>(x);
    }
  }

  void boolean(const std::string& object, const std::string& key, bool& out) const {
    if (const json* v = find(object, key)) {
      if (!v->is_boolean()) {
        fail(object.empty() ? key : object + "." + key, "must be true or false");
      }
      out = v->get<bool>();
    }
  }

  void range(const std::string& object, const std::string& key, double& lo, double& hi, double min, double max) const {
    if (const json* v = find(object, key)) {
      const std::string field = object + "." + key;
      if (!v->is_array() || v->size() != 2 || !(*v)[0].is_number() || !(*v)[1].is_number()) {
        fail(field, "must be [min, max]");
      }
      const double a = (*v)[0].get<double>();
      const double b = (*v)[1].get<double>();
      if (!(a >= min && b <= max && a <= b)) {
        fail(field, "must satisfy " + std::to_string(min) + " <= min <= max <= " + std::to_string(max));
      }
      lo = a;
      hi = b;
    }
  }

 private:
  const json& root_;
  std::string source_;
};

/// Three finite numbers at `key` of `object` (`field` names it in messages).
Eigen::Vector3d vector3(const Reader& r, const json& object, const std::string& key, const std::string& field) {
  const json& v = object[key];
  if (!v.is_array() || v.size() != 3) {
    r.fail(field, "must be [x, y, z]");
  }
  Eigen::Vector3d out;
  for (int k = 0; k < 3; ++k) {
    if (!v[k].is_number() || !std::isfinite(v[k].get<double>())) {
      r.fail(field, "must hold three finite numbers");
    }
    out[k] = v[k].get<double>();
  }
  return out;
}

BoardSpec parseBoard(const Reader& r, const json& board) {
  if (!board.is_object()) {
    r.fail("calibration_board", "must be an object");
  }
  BoardSpec b;
  r.integer("calibration_board", "columns", b.squaresX, 3, 40);
  r.integer("calibration_board", "rows", b.squaresY, 3, 40);
  r.number("calibration_board", "square", b.square, 0.005, 0.2);
  r.number("calibration_board", "margin", b.margin, 0.0, 0.2);
  r.number("calibration_board", "roll_deg", b.rollDeg, -180.0, 180.0);
  if (board.contains("center")) {
    b.centre = vector3(r, board, "center", "calibration_board.center");
  }
  if (board.contains("facing")) {
    b.facing = vector3(r, board, "facing", "calibration_board.facing");
    if (b.facing.norm() < 1e-6) {
      r.fail("calibration_board.facing", "must not be the zero vector");
    }
  }
  b.facing.normalize();
  return b;
}

}  // namespace

SceneSpec parseSceneSpec(const std::string& text, const std::string& source) {
  json root;
  try {
    root = json::parse(text);
  } catch (const json::exception& e) {
    throw core::InputError(source, std::string("not valid JSON: ") + e.what());
  }
  if (!root.is_object()) {
    throw core::InputError(source, "a scene file must be a JSON object");
  }
  const Reader r(root, source);
  if (const auto it = root.find("format");
      it != root.end() && (!it->is_string() || it->get<std::string>() != "pomeseg-scene")) {
    r.fail("format", "must be \"pomeseg-scene\"");
  }
  if (const auto it = root.find("version");
      it != root.end() && (!it->is_number_integer() || it->get<std::int64_t>() != 1)) {
    r.fail("version", "must be 1 (this build reads version 1 scene files)");
  }
  static const std::vector<std::string> known = {"format",       "version",          "name",   "description",
                                                 "trellis",      "apples",           "leaves", "background",
                                                 "extra_apples", "calibration_board"};
  for (const auto& [key, value] : root.items()) {
    if (std::find(known.begin(), known.end(), key) == known.end()) {
      r.fail(key,
             "unknown field (expected one of format, version, name, description, trellis, apples, leaves, "
             "background, extra_apples, calibration_board)");
    }
  }
  SceneSpec s;
  if (const auto it = root.find("name"); it != root.end()) {
    if (!it->is_string()) {
      r.fail("name", "must be a string");
    }
    s.name = it->get<std::string>();
  }
  if (const auto it = root.find("description"); it != root.end() && it->is_string()) {
    s.description = it->get<std::string>();
  }
  if (const auto it = root.find("trellis"); it != root.end() && it->is_boolean()) {
    s.trellis = it->get<bool>();
  } else {
    r.boolean("trellis", "enabled", s.trellis);
    r.number("trellis", "plane_x", s.planeX, 0.3, 3.0);
    r.number("trellis", "center_y", s.centreY, -3.0, 3.0);
    r.number("trellis", "width", s.width, 0.2, 5.0);
    r.number("trellis", "height", s.height, 0.2, 4.0);
    r.number("trellis", "bottom_z", s.bottomZ, -1.0, 2.0);
    r.integer("trellis", "wires", s.wires, 0, 12);
    r.boolean("trellis", "posts", s.posts);
    r.integer("trellis", "trees", s.trees, 0, 12);
  }
  r.integer("apples", "count", s.appleCount, 0, 1000);
  r.number("apples", "cluster_probability", s.clusterProbability, 0.0, 1.0);
  double cmin = s.clusterMin;
  double cmax = s.clusterMax;
  r.range("apples", "cluster_size", cmin, cmax, 2, 8);
  s.clusterMin = static_cast<int>(cmin);
  s.clusterMax = static_cast<int>(cmax);
  r.range("apples", "radius", s.radiusMin, s.radiusMax, 0.01, 0.1);
  r.number("apples", "ellipticity", s.ellipticity, 0.0, 0.3);
  r.range("apples", "depth", s.depthMin, s.depthMax, -0.3, 0.5);
  if (const json* colors = r.find("apples", "colors")) {
    if (!colors->is_object()) {
      r.fail("apples.colors", "must be an object {\"red\", \"bicolour\", \"green\"}");
    }
    s.redShare = s.bicolourShare = s.greenShare = 0.0;
    for (const auto& [key, value] : colors->items()) {
      double* share = key == "red"        ? &s.redShare
                      : key == "bicolour" ? &s.bicolourShare
                      : key == "green"    ? &s.greenShare
                                          : nullptr;
      if (share == nullptr) {
        r.fail("apples.colors." + key, "unknown colour (red, bicolour, green)");
      }
      if (!value.is_number() || !(value.get<double>() >= 0.0)) {
        r.fail("apples.colors." + key, "must be a non-negative number");
      }
      *share = value.get<double>();
    }
    if (s.redShare + s.bicolourShare + s.greenShare <= 0.0) {
      r.fail("apples.colors", "at least one share must be positive");
    }
  }
  r.integer("leaves", "count", s.leafCount, 0, 20000);
  r.range("leaves", "length", s.leafLengthMin, s.leafLengthMax, 0.01, 0.3);
  r.range("leaves", "aspect", s.leafAspectMin, s.leafAspectMax, 0.1, 1.0);
  r.number("leaves", "spread", s.leafSpread, 0.0, 0.5);
  r.number("leaves", "on_apples", s.leavesOnApples, 0.0, 1.0);
  r.number("background", "ground_z", s.groundZ, -3.0, 0.0);
  r.number("background", "wall_x", s.wallX, 1.0, 20.0);
  if (const auto it = root.find("extra_apples"); it != root.end()) {
    if (!it->is_array()) {
      r.fail("extra_apples", "must be an array of {\"center\": [x, y, z], \"radius\", \"color\"}");
    }
    for (std::size_t i = 0; i < it->size(); ++i) {
      const json& a = (*it)[i];
      const std::string field = "extra_apples[" + std::to_string(i) + "]";
      AppleSpec apple;
      if (!a.is_object() || !a.contains("center") || !a["center"].is_array() || a["center"].size() != 3) {
        r.fail(field + ".center", "must be [x, y, z]");
      }
      for (int k = 0; k < 3; ++k) {
        if (!a["center"][k].is_number() || !std::isfinite(a["center"][k].get<double>())) {
          r.fail(field + ".center", "must hold three finite numbers");
        }
        apple.centre[k] = a["center"][k].get<double>();
      }
      if (a.contains("radius")) {
        if (!a["radius"].is_number() || a["radius"].get<double>() < 0.01 || a["radius"].get<double>() > 0.1) {
          r.fail(field + ".radius", "must be within [0.01, 0.1]");
        }
        apple.radius = a["radius"].get<double>();
      }
      if (a.contains("color")) {
        apple.color = a["color"].is_string() ? a["color"].get<std::string>() : "";
        if (apple.color != "red" && apple.color != "bicolour" && apple.color != "green") {
          r.fail(field + ".color", "must be red, bicolour or green");
        }
      }
      s.extraApples.push_back(apple);
    }
  }
  if (const auto it = root.find("calibration_board"); it != root.end() && !it->is_null()) {
    s.board = parseBoard(r, *it);
  }
  return s;
}

SceneSpec readSceneSpec(const std::filesystem::path& path) {
  return parseSceneSpec(io::readTextFile(path, 8U << 20U), path.string());
}

std::string sceneSpecToJson(const SceneSpec& s) {
  json extra = json::array();
  for (const auto& a : s.extraApples) {
    extra.push_back({{"center", {a.centre.x(), a.centre.y(), a.centre.z()}}, {"radius", a.radius}, {"color", a.color}});
  }
  const json root = {{"format", "pomeseg-scene"},
                     {"version", 1},
                     {"name", s.name},
                     {"description", s.description},
                     {"trellis",
                      {{"enabled", s.trellis},
                       {"plane_x", s.planeX},
                       {"center_y", s.centreY},
                       {"width", s.width},
                       {"height", s.height},
                       {"bottom_z", s.bottomZ},
                       {"wires", s.wires},
                       {"posts", s.posts},
                       {"trees", s.trees}}},
                     {"apples",
                      {{"count", s.appleCount},
                       {"cluster_probability", s.clusterProbability},
                       {"cluster_size", {s.clusterMin, s.clusterMax}},
                       {"radius", {s.radiusMin, s.radiusMax}},
                       {"ellipticity", s.ellipticity},
                       {"depth", {s.depthMin, s.depthMax}},
                       {"colors", {{"red", s.redShare}, {"bicolour", s.bicolourShare}, {"green", s.greenShare}}}}},
                     {"leaves",
                      {{"count", s.leafCount},
                       {"length", {s.leafLengthMin, s.leafLengthMax}},
                       {"aspect", {s.leafAspectMin, s.leafAspectMax}},
                       {"spread", s.leafSpread},
                       {"on_apples", s.leavesOnApples}}},
                     {"background", {{"ground_z", s.groundZ}, {"wall_x", s.wallX}}},
                     {"extra_apples", extra}};
  json out = root;
  if (s.board) {
    const BoardSpec& b = *s.board;
    out["calibration_board"] = {{"columns", b.squaresX},
                                {"rows", b.squaresY},
                                {"square", b.square},
                                {"margin", b.margin},
                                {"center", {b.centre.x(), b.centre.y(), b.centre.z()}},
                                {"facing", {b.facing.x(), b.facing.y(), b.facing.z()}},
                                {"roll_deg", b.rollDeg}};
  }
  return out.dump(2);
}

namespace {

/// "trellis-demo, trellis-dense, …" for messages.
std::string presetList() {
  std::string out;
  for (const auto& n : presetNames()) {
    out += (out.empty() ? "" : ", ") + n;
  }
  return out;
}

}  // namespace

const std::vector<std::string>& presetNames() {
  static const std::vector<std::string> names = {"trellis-demo", "trellis-dense", "trellis-deep", "single-apple"};
  return names;
}

SceneSpec loadPreset(const std::string& name, const std::filesystem::path& datasetsDir) {
  const auto& names = presetNames();
  if (std::find(names.begin(), names.end(), name) == names.end()) {
    throw core::InputError("--preset", "unknown preset '" + name + "' (" + presetList() + ")");
  }
  return readSceneSpec(datasetsDir / "scenes" / (name + ".json"));
}

SceneSpec loadScene(const std::string& presetOrFile, const std::filesystem::path& datasetsDir) {
  const auto& names = presetNames();
  if (std::find(names.begin(), names.end(), presetOrFile) != names.end()) {
    return loadPreset(presetOrFile, datasetsDir);
  }
  const std::filesystem::path file(presetOrFile);
  if (file.extension() != ".json" && !std::filesystem::exists(file)) {
    throw core::InputError(
        "--preset", "unknown preset '" + presetOrFile + "' (" + presetList() + ", or a scene file with --scene)");
  }
  return readSceneSpec(file);
}

std::string sceneLabel(const std::string& presetOrFile) {
  const auto& names = presetNames();
  if (std::find(names.begin(), names.end(), presetOrFile) != names.end()) {
    return presetOrFile;
  }
  return std::filesystem::path(presetOrFile).stem().string();
}

}  // namespace pomeseg::sim
