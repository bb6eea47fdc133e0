#include "engine/perception/pipeline_config.h"

#include "engine/core/error.h"
#include "engine/io/json_file.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <set>
#include <sstream>

namespace pomeseg::perception {
namespace {

using nlohmann::json;

class Fields {
 public:
  Fields(const json& object, std::string path, const std::string& source)
      : object_(object), path_(std::move(path)), source_(source) {
    if (!object_.is_object()) {
      fail("", "must be an object");
    }
  }
  ~Fields() = default;
  Fields(const Fields&) = delete;
  Fields& operator=(const Fields&) = delete;

  [[noreturn]] void fail(const std::string& key, const std::string& reason) const {
    throw core::InputError(
        source_, "field '" + (key.empty() ? path_ : path_ + (path_.empty() ? "" : ".") + key) + "' " + reason);
  }
  void number(const char* key, double& out, double lo, double hi) {
    seen_.insert(key);
    if (const auto it = object_.find(key); it != object_.end()) {
      if (!it->is_number() || !std::isfinite(it->get<double>()) || it->get<double>() < lo || it->get<double>() > hi) {
        fail(key,
             "must be a number within [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + it->dump());
      }
      out = it->get<double>();
    }
  }
  void integer(const char* key, int& out, int lo, int hi) {
    double v = out;
    number(key, v, lo, hi);
    if (v != std::floor(v)) {
      fail(key, "must be a whole number");
    }
    out = static_cast<int>(v);
  }
  void count(const char* key, std::size_t& out, double lo, double hi) {
    double v = static_cast<double>(out);
    number(key, v, lo, hi);
    out = static_cast<std::size_t>(v);
  }
  void boolean(const char* key, bool& out) {
    seen_.insert(key);
    if (const auto it = object_.find(key); it != object_.end()) {
      if (!it->is_boolean()) {
        fail(key, "must be true or false");
      }
      out = it->get<bool>();
    }
  }
  void text(const char* key, std::string& out) {
    seen_.insert(key);
    if (const auto it = object_.find(key); it != object_.end()) {
      if (!it->is_string()) {
        fail(key, "must be a string");
      }
      out = it->get<std::string>();
    }
  }
  const json* child(const char* key) {
    seen_.insert(key);
    const auto it = object_.find(key);
    return it == object_.end() ? nullptr : &*it;
  }
  void finish() const {
    for (const auto& [key, value] : object_.items()) {
      if (seen_.count(key) == 0) {
        fail(key, "is not a known setting");
      }
    }
  }
  [[nodiscard]] bool has(const char* key) const { return object_.contains(key); }

 private:
  const json& object_;
  std::string path_;
  const std::string& source_;
  std::set<std::string> seen_;
};

}  // namespace

PipelineConfig defaultPipelineConfig() {
  PipelineConfig c;
  c.color = *colorFilterPreset(c.colorPreset);
  return c;
}

PipelineConfig pipelineConfigFromJson(const json& root, const std::string& source, const PipelineConfig& base) {
  PipelineConfig c = base;
  Fields top(root, "", source);
  if (const json* view = top.child("view")) {
    Fields f(*view, "view", source);
    f.boolean("range_enabled", c.rangeEnabled);
    f.number("range_min", c.rangeMin, 0.0, 10.0);
    f.number("range_max", c.rangeMax, 0.0, 20.0);
    f.number("voxel", c.viewVoxel, 0.0005, 0.1);
    f.number("smoothing_range_m", c.depthSmoothing.rangeSigma, 0.0, 0.2);
    f.number("smoothing_sigma_px", c.depthSmoothing.spatialSigma, 0.1, 10.0);
    f.finish();
    if (c.rangeMin >= c.rangeMax) {
      f.fail("range_min", "must be smaller than range_max");
    }
  }
  if (const json* outliers = top.child("outliers")) {
    Fields f(*outliers, "outliers", source);
    f.boolean("enabled", c.outliers.enabled);
    f.integer("neighbours", c.outliers.neighbours, 2, 500);
    f.number("stddev_factor", c.outliers.stddevFactor, 0.1, 20.0);
    f.finish();
  }
  if (const json* reg = top.child("registration")) {
    Fields f(*reg, "registration", source);
    auto& r = c.registration;
    f.boolean("enabled", r.enabled);
    f.boolean("anchor_to_arm", c.anchorToArm);
    f.number("voxel", r.voxel, 0.001, 0.1);
    f.count("max_source_points", r.maxSourcePoints, 100, 1e6);
    f.integer("iterations_per_stage", r.iterationsPerStage, 1, 500);
    f.integer("normal_neighbours", r.normalNeighbours, 4, 200);
    f.number("max_rms_residual", r.maxRmsResidual, 1e-5, 1.0);
    f.number("min_inlier_ratio", r.minInlierRatio, 0.0, 1.0);
    f.number("max_correction_m", r.maxCorrectionTranslation, 0.0, 10.0);
    double degrees = r.maxCorrectionRotation * 180.0 / std::numbers::pi;
    f.number("max_correction_deg", degrees, 0.0, 180.0);
    r.maxCorrectionRotation = degrees * std::numbers::pi / 180.0;
    if (const json* d = f.child("distances")) {
      if (!d->is_array() || d->empty()) {
        f.fail("distances", "must be a non-empty array of metres, coarse to fine");
      }
      r.distances.clear();
      for (const auto& v : *d) {
        if (!v.is_number() || !(v.get<double>() > 0.0) || v.get<double>() > 1.0) {
          f.fail("distances", "must hold numbers within (0, 1] m");
        }
        r.distances.push_back(v.get<double>());
      }
    }
    f.finish();
  }
  if (const json* map = top.child("map")) {
    Fields f(*map, "map", source);
    f.number("voxel", c.mapVoxel, 0.0005, 0.1);
    f.finish();
  }
  if (const json* color = top.child("color_filter")) {
    Fields f(*color, "color_filter", source);
    f.boolean("enabled", c.color.enabled);
    std::string preset = c.colorPreset;
    f.text("preset", preset);
    if (!preset.empty()) {
      const auto p = colorFilterPreset(preset);
      if (!p) {
        f.fail("preset", "'" + preset + "' is not a preset (red, green, bicolour, apples, or \"\" for custom models)");
      }
      c.color.models = p->models;
    }
    c.colorPreset = f.has("preset") ? preset : (f.has("models") ? std::string() : c.colorPreset);
    double scale = c.color.toleranceScale;
    f.number("tolerance_scale", scale, 0.0, 20.0);
    c.color.toleranceScale = static_cast<float>(scale);
    double minSaturation = c.color.minSaturation;
    f.number("min_saturation", minSaturation, 0.0, 1.0);
    c.color.minSaturation = static_cast<float>(minSaturation);
    if (const json* models = f.child("models")) {
      const auto bad = [&] {
        f.fail("models", "must be an array of [h, s, v, tolerance], h s v within [0, 1], tolerance within (0, 2]");
      };
      if (!models->is_array() || models->empty()) {
        bad();
      }
      c.color.models.clear();
      for (const auto& m : *models) {
        if (!m.is_array() || m.size() != 4) {
          bad();
        }
        ColorModel model;
        for (int k = 0; k < 4; ++k) {
          if (!m[k].is_number()) {
            bad();
          }
        }
        for (int k = 0; k < 3; ++k) {
          const double v = m[k].get<double>();
          if (v < 0.0 || v > 1.0) {
            bad();
          }
          model.hsv[k] = static_cast<float>(v);
        }
        const double tolerance = m[3].get<double>();
        if (!(tolerance > 0.0) || tolerance > 2.0) {
          bad();
        }
        model.tolerance = static_cast<float>(tolerance);
        c.color.models.push_back(model);
      }
      if (f.has("preset") && !c.colorPreset.empty()) {
        f.fail("models", "give either a preset or models, not both");
      }
      c.colorPreset.clear();
    }
    if (const json* w = f.child("weights")) {
      if (!w->is_array() || w->size() != 3) {
        f.fail("weights", "must be [h, s, v] weights");
      }
      for (int k = 0; k < 3; ++k) {
        if (!(*w)[k].is_number() || (*w)[k].get<double>() < 0.0) {
          f.fail("weights", "must be non-negative numbers");
        }
        c.color.weights[k] = (*w)[k].get<float>();
      }
    }
    std::string model = c.color.learnedPath;
    f.text("model", model);
    if (f.has("model")) {
      c.color.learned.reset();
      c.color.learnedPath.clear();
    }
    if (!model.empty()) {
      // Relative to the file that names it (a config beside its model stays movable).
      std::filesystem::path resolved(model);
      if (resolved.is_relative() && std::filesystem::is_regular_file(source)) {
        resolved = std::filesystem::path(source).parent_path() / resolved;
      }
      try {
        c.color.learned = std::make_shared<const LearnedColorModel>(LearnedColorModel::read(resolved));
      } catch (const core::InputError& e) {
        f.fail("model", "cannot be used: " + std::string(e.what()));
      }
      c.color.learnedPath = std::filesystem::absolute(resolved).lexically_normal().string();
    }
    if (c.color.learned) {
      double threshold = c.color.learned->threshold();
      f.number("model_threshold", threshold, -50.0, 50.0);
      if (threshold != c.color.learned->threshold()) {
        c.color.learned = std::make_shared<const LearnedColorModel>(c.color.learned->withThreshold(threshold));
      }
    } else if (f.has("model_threshold")) {
      f.fail("model_threshold", "needs a model");
    }
    f.finish();
  }
  if (const json* sv = top.child("supervoxels")) {
    Fields f(*sv, "supervoxels", source);
    auto& s = c.supervoxels;
    f.boolean("enabled", c.supervoxelsEnabled);
    f.number("voxel_resolution", s.voxelResolution, 0.0005, 0.2);
    f.number("seed_resolution", s.seedResolution, 0.001, 1.0);
    f.number("color_importance", s.colorImportance, 0.0, 100.0);
    f.number("spatial_importance", s.spatialImportance, 0.0, 100.0);
    f.number("normal_importance", s.normalImportance, 0.0, 100.0);
    f.integer("refine_iterations", s.refineIterations, 0, 20);
    f.count("min_points", s.minPoints, 1, 1e6);
    f.finish();
    if (s.seedResolution < s.voxelResolution) {
      f.fail("seed_resolution", "must not be smaller than voxel_resolution");
    }
  }
  top.finish();
  return c;
}

PipelineConfig readPipelineConfig(const std::string& path) {
  return pipelineConfigFromJson(io::readJsonFile(path), path);
}

json pipelineConfigToJson(const PipelineConfig& c) {
  json color = {{"enabled", c.color.enabled},
                {"preset", c.colorPreset},
                {"tolerance_scale", c.color.toleranceScale},
                {"min_saturation", c.color.minSaturation},
                {"weights", {c.color.weights.x(), c.color.weights.y(), c.color.weights.z()}}};
  if (c.color.learned) {
    color["model"] = c.color.learnedPath;
    color["model_threshold"] = c.color.learned->threshold();
  }
  if (c.colorPreset.empty()) {  // custom models; a preset names its own
    json models = json::array();
    for (const auto& m : c.color.models) {
      models.push_back({m.hsv.x(), m.hsv.y(), m.hsv.z(), m.tolerance});
    }
    color["models"] = models;
  }
  const auto& r = c.registration;
  const auto& s = c.supervoxels;
  return {{"view",
           {{"range_enabled", c.rangeEnabled},
            {"range_min", c.rangeMin},
            {"range_max", c.rangeMax},
            {"voxel", c.viewVoxel},
            {"smoothing_range_m", c.depthSmoothing.rangeSigma},
            {"smoothing_sigma_px", c.depthSmoothing.spatialSigma}}},
          {"outliers",
           {{"enabled", c.outliers.enabled},
            {"neighbours", c.outliers.neighbours},
            {"stddev_factor", c.outliers.stddevFactor}}},
          {"registration",
           {{"enabled", r.enabled},
            {"anchor_to_arm", c.anchorToArm},
            {"voxel", r.voxel},
            {"max_source_points", r.maxSourcePoints},
            {"distances", r.distances},
            {"iterations_per_stage", r.iterationsPerStage},
            {"normal_neighbours", r.normalNeighbours},
            {"max_rms_residual", r.maxRmsResidual},
            {"min_inlier_ratio", r.minInlierRatio},
            {"max_correction_m", r.maxCorrectionTranslation},
            {"max_correction_deg", r.maxCorrectionRotation * 180.0 / std::numbers::pi}}},
          {"map", {{"voxel", c.mapVoxel}}},
          {"color_filter", color},
          {"supervoxels",
           {{"enabled", c.supervoxelsEnabled},
            {"voxel_resolution", s.voxelResolution},
            {"seed_resolution", s.seedResolution},
            {"color_importance", s.colorImportance},
            {"spatial_importance", s.spatialImportance},
            {"normal_importance", s.normalImportance},
            {"refine_iterations", s.refineIterations},
            {"min_points", s.minPoints}}}};
}

}  // namespace pomeseg::perception
