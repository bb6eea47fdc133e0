// libFuzzer target: a run's configuration (`pomeseg-cli scan --config FILE`, a batch's `--config` and its rows'
// `config` cells, the GUI's Pipeline settings file): the perception sections, the "segmentation" object and the
// "camera" object that picks a camera profile's defaults. The input is the JSON text. It gives a configuration or
// throws core::InputError with a one-line reason; a configuration that is accepted must write back to a document
// that reads as the same configuration (so no NaN, infinity or out-of-range value slips through a round trip), and
// the sampler overrides a command line may add (sweeps, chains, α, minimum parts) are applied to it the same way.
// Anything else (another exception, a crash, ASan / UBSan) is a finding.
//
// The seeds in corpus/run-config are the engine's own documents: POMESEG_FUZZ_WRITE_SEEDS=DIR bin/run_config_fuzzer
// writes the defaults (what `pomeseg-cli config` prints), each camera profile's, and small documents of one section.
#include "engine/core/camera_profile.h"
#include "engine/core/error.h"
#include "engine/scan/run_config.h"
#include "tests/fuzz/fuzz_checks.h"

#include <nlohmann/json.hpp>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace {

using namespace pomeseg;

void readAndRoundTrip(const std::string& text) {
  const scan::RunConfig config = scan::runConfigFromText(text, "fuzz.json");
  const nlohmann::json written = scan::runConfigToJson(config);
  scan::RunConfig again;
  try {
    again = scan::runConfigFromJson(written, "written");
  } catch (const core::InputError&) {
    std::abort();  // an accepted configuration must read back
  }
  if (scan::runConfigToJson(again) != written) {
    std::abort();  // and read back as itself
  }
  // A command line's overrides on top (the values a user may type: each accepted or refused in one line).
  scan::SamplerOverrides overrides;
  overrides.sweeps = static_cast<int>(text.size() % 7) * 50 - 50;
  overrides.chains = static_cast<int>(text.size() % 5) - 1;
  overrides.concentration = text.empty() ? 1.0 : static_cast<double>(static_cast<unsigned char>(text[0])) - 40.0;
  scan::RunConfig overridden = config;
  fuzz::expectValueOrInputError([&] { scan::applyOverrides(overridden, overrides); });
}

void writeSeeds(const std::filesystem::path& out) {
  std::filesystem::create_directories(out);
  const auto write = [&](const std::string& name, const std::string& text) {
    readAndRoundTrip(text);  // every seed must be a valid configuration
    std::ofstream(out / (name + ".json"), std::ios::binary) << text;
  };
  write("defaults", scan::runConfigToJson().dump(1));
  for (const core::CameraProfile& profile : core::cameraProfiles()) {
    write("camera-" + profile.name,
          nlohmann::json{{"camera", {{"profile", profile.name}, {"working_distance", 1.2}}}}.dump());
  }
  write("segmentation-only", R"({"segmentation": {"sweeps": 60, "burn_in": 20, "chains": 2}})");
  write("colour-preset", R"({"color_filter": {"preset": "bicolour"}, "map": {"voxel": 0.004}})");
  write("empty", "{}");
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** /*argv*/) {
  fuzz::writeSeedsIfAsked(writeSeeds);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  fuzz::expectValueOrInputError([&] { readAndRoundTrip(text); });
  return 0;
}
