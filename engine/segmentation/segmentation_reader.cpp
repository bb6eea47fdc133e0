#include "engine/segmentation/segmentation_reader.h"

#include "engine/core/error.h"
#include "engine/io/json_file.h"

#include <nlohmann/json.hpp>

namespace pomeseg::segmentation {
namespace {

using nlohmann::json;

Eigen::Vector3d vector3(const json& value) {
  if (!value.is_array() || value.size() != 3) {
    throw json::type_error::create(302, "expected [x, y, z]", &value);
  }
  return {value[0].get<double>(), value[1].get<double>(), value[2].get<double>()};
}

AppleEstimate appleFromJson(const json& a) {
  AppleEstimate apple;
  apple.id = a.at("id").get<int>();
  apple.centre = vector3(a.at("center"));
  apple.centreStd = vector3(a.value("center_std", json::array({0.0, 0.0, 0.0})));
  apple.radius = a.at("radius").get<double>();
  apple.radiusMean = a.value("radius_mean", apple.radius);
  apple.radiusStd = a.value("radius_std", 0.0);
  const json radiusCi = a.value("radius_ci", json::array({apple.radius, apple.radius}));
  apple.radiusLow = radiusCi.at(0).get<double>();
  apple.radiusHigh = radiusCi.at(1).get<double>();
  const json radiusCi50 = a.value("radius_ci50", radiusCi);
  apple.radiusQ25 = radiusCi50.at(0).get<double>();
  apple.radiusQ75 = radiusCi50.at(1).get<double>();
  if (const auto ci = a.find("center_ci"); ci != a.end()) {
    apple.centreLow = vector3(ci->at(0));
    apple.centreHigh = vector3(ci->at(1));
  } else {
    apple.centreLow = apple.centreHigh = apple.centre;
  }
  if (const auto ci = a.find("center_ci50"); ci != a.end()) {
    apple.centreQ25 = vector3(ci->at(0));
    apple.centreQ75 = vector3(ci->at(1));
  } else {
    apple.centreQ25 = apple.centreQ75 = apple.centre;
  }
  apple.parts = a.value("n_parts", 0);
  apple.probability = a.value("probability", 1.0);
  apple.fitRms = a.value("fit_rms_m", 0.0);
  apple.normalAgreement = a.value("normal_agreement", 1.0);
  apple.freeSpaceRays = a.value("free_space_rays", 0);
  apple.seenThrough = a.value("seen_through", 0.0);
  apple.seenFraction = a.value("seen_fraction", 0.0);
  return apple;
}

}  // namespace

SegmentationResult readSegmentation(const std::filesystem::path& run) {
  const std::filesystem::path applesFile = run / "apples.json";
  const std::filesystem::path segmentationFile = run / "segmentation.json";
  const json apples = io::readJsonFile(applesFile);
  const json segmentation = io::readJsonFile(segmentationFile, 1U << 30U);
  SegmentationResult result;
  try {
    if (apples.value("format", std::string()) != "pomeseg-apples") {
      throw core::InputError(applesFile.string(), "not a pomeseg apples file");
    }
    result.method = apples.value("method", segmentation.value("method", std::string("dp-gpis")));
    for (const json& a : apples.at("apples")) {
      result.apples.push_back(appleFromJson(a));
    }
  } catch (const json::exception& e) {
    throw core::InputError(applesFile.string(), std::string("malformed: ") + e.what());
  }
  try {
    if (!segmentation.is_object() || !segmentation.contains("parts")) {
      throw core::InputError(segmentationFile.string(), "not a run's segmentation (no parts)");
    }
    const json& parts = segmentation.at("parts");
    for (const json& part : parts) {
      result.posterior.entropy.push_back(part.value("entropy", 0.0));
      result.posterior.object.push_back(part.value("object", -1));
      result.posterior.cluster.push_back(part.value("cluster", -1));
      result.posterior.backgroundProbability.push_back(part.value("background_probability", 1.0));
      result.posterior.associationProbability.push_back(part.value("association_probability", 1.0));
    }
    for (const json& object : segmentation.value("objects", json::array())) {
      const int id = object.at("id").get<int>();
      for (AppleEstimate& apple : result.apples) {
        if (apple.id == id) {
          apple.partIds = object.at("parts").get<std::vector<std::uint32_t>>();
        }
      }
    }
    if (const auto samples = segmentation.find("samples"); samples != segmentation.end() && samples->is_object()) {
      result.run.sweepsDone = samples->value("sweeps", 0);
      result.config.sampler.burnIn = samples->value("burn_in", result.config.sampler.burnIn);
      result.run.seconds = samples->value("seconds", 0.0);
      result.run.secondsPerSweep = samples->value("seconds_per_sweep", 0.0);
      result.seconds = result.run.seconds;
      result.continued = samples->value("continued", false);
      for (const json& trace : samples->value("traces", json::array())) {
        result.run.logJointTrace.push_back(trace.at("log_joint").get<std::vector<double>>());
        result.run.componentTrace.push_back(trace.at("components").get<std::vector<int>>());
      }
    }
  } catch (const json::exception& e) {
    throw core::InputError(segmentationFile.string(), std::string("malformed: ") + e.what());
  }
  for (const AppleEstimate& apple : result.apples) {
    for (const std::uint32_t part : apple.partIds) {
      if (part >= result.posterior.entropy.size()) {
        throw core::InputError(segmentationFile.string(), "apple " + std::to_string(apple.id) + " names part " +
                                                              std::to_string(part) + " of " +
                                                              std::to_string(result.posterior.entropy.size()));
      }
    }
  }
  return result;
}

}  // namespace pomeseg::segmentation
