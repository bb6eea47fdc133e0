#include "engine/segmentation/segmentation_reader.h"

#include "engine/core/error.h"
#include "engine/io/json_file.h"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <limits>

namespace pomeseg::segmentation {
namespace {

using nlohmann::json;

Eigen::Vector3d vector3(const json& value) {
  if (!value.is_array() || value.size() != 3) {
    throw json::type_error::create(302, "expected [x, y, z]", &value);
  }
  return {value[0].get<double>(), value[1].get<double>(), value[2].get<double>()};
}

/// An int field (a float such as 1e50 would overflow nlohmann's get<int>()): a json type error when it is not one.
int intOf(const json& value) {
  if (!value.is_number_integer() || value.get<std::int64_t>() < std::numeric_limits<int>::min() ||
      value.get<std::int64_t>() > std::numeric_limits<int>::max()) {
    throw json::type_error::create(302, "expected an int, got " + value.dump().substr(0, 40), &value);
  }
  return static_cast<int>(value.get<std::int64_t>());
}

/// An optional int field of `object`, or `fallback`.
int intOr(const json& object, const char* key, int fallback) {
  const auto it = object.find(key);
  return it == object.end() ? fallback : intOf(*it);
}

AppleEstimate appleFromJson(const json& a) {
  AppleEstimate apple;
  apple.id = intOf(a.at("id"));
  apple.centre = vector3(a.at("center"));
  apple.centreStd = vector3(a.value("center_std", json::array({0.0, 0.0, 0.0})));
  // Files written before the intervals were named came from runs whose intervals were read as the posterior's.
  if (const auto kind = a.find("intervals"); kind != a.end()) {
    const std::string name = kind->is_string() ? kind->get<std::string>() : std::string();
    if (name == "assignments") {
      apple.intervals = IntervalKind::AssignmentsOnly;
    } else if (name == "none") {
      apple.intervals = IntervalKind::None;
    } else if (name != "posterior") {
      throw json::type_error::create(302, "intervals must be \"posterior\", \"assignments\" or \"none\"", &*kind);
    }
  }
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
  apple.parts = intOr(a, "n_parts", 0);
  apple.probability = a.value("probability", 1.0);
  apple.fitRms = a.value("fit_rms_m", 0.0);
  apple.normalAgreement = a.value("normal_agreement", 1.0);
  apple.freeSpaceRays = intOr(a, "free_space_rays", 0);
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
      result.posterior.object.push_back(intOr(part, "object", -1));
      result.posterior.cluster.push_back(intOr(part, "cluster", -1));
      result.posterior.backgroundProbability.push_back(part.value("background_probability", 1.0));
      result.posterior.associationProbability.push_back(part.value("association_probability", 1.0));
    }
    for (const json& object : segmentation.value("objects", json::array())) {
      const int id = intOf(object.at("id"));
      for (AppleEstimate& apple : result.apples) {
        if (apple.id == id) {
          apple.partIds.clear();
          for (const json& part : object.at("parts")) {
            const int index = intOf(part);
            if (index < 0) {
              throw json::type_error::create(302, "a part index is negative", &part);
            }
            apple.partIds.push_back(static_cast<std::uint32_t>(index));
          }
        }
      }
    }
    if (const auto samples = segmentation.find("samples"); samples != segmentation.end() && samples->is_object()) {
      result.run.sweepsDone = intOr(*samples, "sweeps", 0);
      result.config.sampler.burnIn = intOr(*samples, "burn_in", result.config.sampler.burnIn);
      result.run.seconds = samples->value("seconds", 0.0);
      result.run.secondsPerSweep = samples->value("seconds_per_sweep", 0.0);
      result.seconds = result.run.seconds;
      result.continued = samples->value("continued", false);
      for (const json& trace : samples->value("traces", json::array())) {
        result.run.logJointTrace.push_back(trace.at("log_joint").get<std::vector<double>>());
        std::vector<int> components;
        for (const json& count : trace.at("components")) {
          components.push_back(intOf(count));
        }
        result.run.componentTrace.push_back(std::move(components));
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
