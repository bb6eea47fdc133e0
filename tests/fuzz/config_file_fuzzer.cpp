// libFuzzer target: the JSON and text files that configure pomeseg, on arbitrary bytes: scene files (--scene),
// intrinsics.json, workcell files, camera mount files, and a pose line of poses.txt (TUM). Each parse gives a value or
// throws core::InputError with a one-line reason; anything else (another exception, a crash, ASan / UBSan) is a
// finding. Values that are read must hold what their readers promise: intrinsics without a problem, a scene spec that
// writes back and reads again, finite poses.
#include "engine/core/error.h"
#include "engine/core/pose.h"
#include "engine/io/json_file.h"
#include "engine/planning/workcell.h"
#include "engine/robot/mount_file.h"
#include "engine/session/session.h"
#include "engine/sim/scene_spec.h"
#include "tests/fuzz/fuzz_checks.h"

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <functional>
#include <string>

namespace {

using namespace pomeseg;
using fuzz::expectValueOrInputError;

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  expectValueOrInputError([&] {
    const sim::SceneSpec spec = sim::parseSceneSpec(text, "scene.json");
    (void)sim::parseSceneSpec(sim::sceneSpecToJson(spec), "scene.json (written back)");
  });
  expectValueOrInputError([&] {
    const nlohmann::json json = io::parseJson(text, "file.json");
    expectValueOrInputError([&] {
      if (session::intrinsicsFromJson(json, "intrinsics.json").problem()) {
        std::abort();  // intrinsics that are read must be usable
      }
    });
    expectValueOrInputError([&] { (void)planning::workcellFromJson(json, "workcell.json"); });
    expectValueOrInputError([&] { (void)robot::mountFromJson(json, "mount.json"); });
  });
  if (const auto pose = core::parseTum(text)) {
    if (!pose->matrix().allFinite()) {
      std::abort();  // a pose line that parses is a finite rigid transform
    }
  }
  return 0;
}
