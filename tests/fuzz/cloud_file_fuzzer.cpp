// libFuzzer target: the point cloud and label files a user hands pomeseg, on arbitrary bytes. The bytes are written
// to a file read as PCD (ASCII, binary, binary_compressed: the header says which) and as PLY (ASCII, binary LE / BE),
// through the header check and the whole reader (PCL's, behind pomeseg's checks), with NaN points dropped and kept;
// as a labelled cloud; as SemanticKITTI `.label` (for the cloud size the bytes imply, and a fixed one) and `.bin`;
// and as a class table. Each read gives a valid value or throws core::InputError with a one-line reason; anything
// else (another exception, a crash, ASan / UBSan) is a finding.
#include "engine/core/error.h"
#include "engine/core/point_labels.h"
#include "engine/io/cloud_reader.h"
#include "engine/io/label_files.h"
#include "tests/fuzz/fuzz_checks.h"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <unistd.h>

namespace {

using namespace pomeseg;
using fuzz::expectValueOrInputError;

const std::filesystem::path& fuzzFolder() {
  static const std::filesystem::path folder = [] {
    const auto base = std::filesystem::temp_directory_path() / ("pomeseg-cloud-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(base);
    return base;
  }();
  return folder;
}

std::filesystem::path writeInput(const std::string& name, const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path path = fuzzFolder() / name;
  std::ofstream(path, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

void checkCloud(const core::PointCloud& cloud, bool finiteOnly) {
  if (!cloud.valid() || cloud.empty()) {
    std::abort();
  }
  if (finiteOnly) {
    for (const auto& p : cloud.points) {
      if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.z())) {
        std::abort();
      }
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const core::ClassTable table = core::ClassTable::standard();
  for (const char* name : {"c.pcd", "c.ply"}) {
    const std::filesystem::path path = writeInput(name, data, size);
    expectValueOrInputError([&] { (void)io::readCloudHeader(path); });
    for (const bool keep : {false, true}) {
      expectValueOrInputError([&] {
        io::CloudReadOptions options;
        options.keepNonFinite = keep;
        const io::LoadedCloud loaded = io::readCloud(path, options);
        checkCloud(loaded.cloud, !keep);
      });
    }
    expectValueOrInputError([&] {
      const io::LabelledCloud labelled = io::readLabelledCloud(path, table);
      checkCloud(labelled.cloud, true);
      if (labelled.labels.size() != labelled.cloud.size()) {
        std::abort();
      }
    });
  }
  const std::filesystem::path label = writeInput("c.label", data, size);
  for (const std::size_t points : {size / 4, std::size_t{16}}) {
    expectValueOrInputError([&] {
      if (io::readSemanticKittiLabels(label, points, table).size() != points) {
        std::abort();
      }
    });
  }
  const std::filesystem::path bin = writeInput("c.bin", data, size);
  expectValueOrInputError([&] {
    if (!io::readKittiBin(bin).valid()) {
      std::abort();
    }
  });
  const std::filesystem::path classes = writeInput("classes.json", data, size);
  expectValueOrInputError([&] {
    if (io::readClassTable(classes).problem()) {
      std::abort();  // a table that is read must be usable
    }
  });
  return 0;
}
