#include "engine/sim/realism.h"

#include "engine/core/error.h"

#include <algorithm>
#include <sstream>

namespace pomeseg::sim {

const std::vector<RealismEffect>& realismEffects() {
  static const std::vector<RealismEffect> effects = {
      {"light", "the sun, sky, shadows, highlights, backlit leaves and auto exposure (the old white light)"},
      {"shadows", "cast shadows only"},
      {"highlights", "specular highlights on apple skin and the sheen of leaves"},
      {"white-balance", "per-view white balance and exposure drift"},
      {"camera-colour", "the colour camera's muted rendition (chroma kept in full)"},
      {"washout", "the SR300's infrared washout in direct sun (holes and extra noise)"},
      {"ripple", "spatially correlated depth noise"},
      {"depth-bias", "depth bias with range and angle of incidence"},
      {"misregistration", "the colour-to-depth misregistration"},
      {"intrinsics", "the error of the reported intrinsics"},
      {"calibration", "the cell's joint offsets and hand-eye error (the per-view FK error stays: --fk-error-*)"},
      {"leaves-on-apples", "leaves lying on apples"},
  };
  return effects;
}

std::vector<std::string> splitEffectList(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) {
    item.erase(0, item.find_first_not_of(" \t"));
    item.erase(item.find_last_not_of(" \t") + 1);
    if (!item.empty()) {
      out.push_back(item);
    }
  }
  return out;
}

void turnOffEffects(const std::vector<std::string>& effects, SimulationOptions& options, SceneSpec& spec) {
  const auto known = [](const std::string& name) {
    const auto& all = realismEffects();
    return std::any_of(all.begin(), all.end(), [&](const RealismEffect& e) { return e.name == name; });
  };
  for (const std::string& name : effects) {
    if (name != "all" && !known(name)) {
      std::string list = "all";
      for (const auto& e : realismEffects()) {
        list += ", " + e.name;
      }
      throw core::InputError("--ideal", "unknown effect '" + name + "' (known: " + list + ")");
    }
  }
  const auto off = [&](const std::string& name) {
    return std::find(effects.begin(), effects.end(), name) != effects.end() ||
           std::find(effects.begin(), effects.end(), "all") != effects.end();
  };
  Illumination& light = options.light;
  SensorNoise& noise = options.noise;
  if (off("light")) {
    light.realistic = false;
  }
  if (off("shadows")) {
    light.castShadows = false;
  }
  if (off("highlights")) {
    light.specular = 0.F;
    light.leafSheen = 0.F;
  }
  if (off("white-balance")) {
    light.whiteBalanceJitter = 0.F;
    light.exposureSigma = 0.F;
  }
  if (off("camera-colour")) {
    light.cameraSaturation = 1.F;
  }
  if (off("washout")) {
    noise.sunlightDropout = 0.0;
    noise.sunlitNoiseGain = 0.0;
  }
  if (off("ripple")) {
    noise.correlatedNoiseRatio = 0.0;
  }
  if (off("depth-bias")) {
    noise.rangeBiasK = 0.0;
    noise.incidenceBiasK = 0.0;
  }
  if (off("misregistration")) {
    noise.colorShiftU = 0;
    noise.colorShiftV = 0;
  }
  if (off("intrinsics")) {
    noise.focalError = 0.0;
    noise.principalPointErrorU = 0.0;
    noise.principalPointErrorV = 0.0;
  }
  if (off("calibration")) {
    options.calibration = Miscalibration::none();
  }
  if (off("leaves-on-apples")) {
    spec.leavesOnApples = 0.0;
  }
}

}  // namespace pomeseg::sim
