// libFuzzer target: a RealSense `.bag` (ROS 1 bag v2.0) someone hands pomeseg (`import-bag`, a batch's bag item, the
// GUI's File > Import Bag). The input is written to a file and imported into a session folder (pomeseg's own bag
// reader: records, chunks uncompressed / LZ4 / BZ2, connections, roscpp's deserialisation of every message kind it
// uses; then pairing, alignment and the session's PNGs); an import that succeeds is read back as a session, every
// frame. Each gives a valid value or throws core::InputError with a one-line reason; anything else (another
// exception, a crash, ASan / UBSan, an allocation the file's size cannot justify) is a finding.
//
// The seeds in corpus/bag are tiny bags written by the official rosbag library: tests/fuzz/make_bag_seeds.py.
#include "engine/core/error.h"
#include "engine/rosbridge/realsense_bag.h"
#include "engine/session/session_reader.h"
#include "tests/fuzz/fuzz_checks.h"

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

namespace {

using namespace pomeseg;

const std::filesystem::path& workFolder() {
  static const auto folder =
      std::filesystem::temp_directory_path() / ("pomeseg-bag-fuzz-" + std::to_string(::getpid()));
  return folder;
}

void importAndReadBack(const std::filesystem::path& bag, const std::filesystem::path& session) {
  rosbridge::BagImportOptions options;
  options.maxFrames = 3;
  const rosbridge::BagImportSummary summary = rosbridge::importRealSenseBag(bag, session, options, true);
  const session::SessionReader reader(session);
  if (reader.size() != summary.frames) {
    std::abort();  // the summary says what was written
  }
  for (std::size_t i = 0; i < reader.size(); ++i) {
    const session::Frame frame = reader.readFrame(i);
    if (frame.color.width != reader.camera().width || frame.depth.height != reader.camera().height) {
      std::abort();  // the reader promises images of the camera's size
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::filesystem::remove_all(workFolder());
  std::filesystem::create_directories(workFolder());
  const auto bag = workFolder() / "input.bag";
  std::ofstream(bag, std::ios::binary).write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  fuzz::expectValueOrInputError([&] { importAndReadBack(bag, workFolder() / "session"); });
  return 0;
}
