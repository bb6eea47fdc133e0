// libFuzzer target: the folders someone else hands pomeseg — a session folder (session.json, poses.txt,
// scene_gt.json, a frame's colour, depth and label PNGs) and a label project (the .pomeseg JSON, its cloud and its
// suggestions). The input's first byte picks which (even: session, odd: project); the rest is split at "\n@@\n" into
// the folder's files, in that order. The folder is opened and every frame read (or the project read); each gives a
// valid value or throws core::InputError with a one-line reason; anything else (another exception, a crash,
// ASan / UBSan) is a finding.
//
// The seeds in corpus/folder come from the engine's own writers: POMESEG_FUZZ_WRITE_SEEDS=DIR bin/folder_fuzzer
// writes them to DIR and exits.
#include "engine/annotation/label_project.h"
#include "engine/core/error.h"
#include "engine/session/session_reader.h"
#include "engine/session/session_writer.h"
#include "tests/fuzz/fuzz_checks.h"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

namespace {

using namespace pomeseg;
using fuzz::expectValueOrInputError;

constexpr const char* kSeparator = "\n@@\n";
const std::vector<std::string> kSessionFiles{"session.json",     "poses.txt",        "scene_gt.json",
                                             "color/000000.png", "depth/000000.png", "labels/000000.png"};
const std::vector<std::string> kProjectFiles{"p.pomeseg", "p.cloud.1.pcd", "p.suggestions.1.label"};

std::vector<std::string> splitParts(const std::string& bytes) {
  std::vector<std::string> parts;
  std::size_t from = 0;
  for (std::size_t at = bytes.find(kSeparator); at != std::string::npos; at = bytes.find(kSeparator, from)) {
    parts.push_back(bytes.substr(from, at - from));
    from = at + std::string(kSeparator).size();
  }
  parts.push_back(bytes.substr(from));
  return parts;
}

std::string readWhole(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// A fresh folder holding `parts` under `names` (missing parts: no file).
std::filesystem::path writeFolder(const std::vector<std::string>& parts, const std::vector<std::string>& names) {
  static const auto base =
      std::filesystem::temp_directory_path() / ("pomeseg-folder-fuzz-" + std::to_string(::getpid()));
  std::filesystem::remove_all(base);
  for (std::size_t i = 0; i < names.size() && i < parts.size(); ++i) {
    const auto path = base / names[i];
    std::filesystem::create_directories(path.parent_path());
    std::ofstream(path, std::ios::binary) << parts[i];
  }
  std::filesystem::create_directories(base);
  return base;
}

void checkSession(const std::filesystem::path& folder) {
  const session::SessionReader reader(folder);
  for (std::size_t i = 0; i < reader.size() && i < 4; ++i) {
    const session::Frame frame = reader.readFrame(i);
    if (frame.color.width != reader.camera().width || frame.depth.height != reader.camera().height) {
      std::abort();  // the reader promises images of the camera's size
    }
  }
}

void checkProject(const std::filesystem::path& folder) {
  const annotation::LabelProject project = annotation::readLabelProject(folder / "p.pomeseg");
  if (project.labels.size() != project.cloud.size() ||
      (project.suggestions && project.suggestions->size() != project.cloud.size())) {
    std::abort();  // the reader promises labels for every point
  }
}

/// The project's cloud file as ASCII PCD with the same fields (the binary one is padded to 4 KiB, too long a seed).
void rewriteCloudAsAscii(const std::filesystem::path& file, const annotation::LabelProject& project) {
  const bool entropy = project.suggestions.has_value();
  std::ostringstream text;
  text << "VERSION 0.7\nFIELDS x y z label object" << (entropy ? " entropy" : "") << "\nSIZE 4 4 4 4 4"
       << (entropy ? " 4" : "") << "\nTYPE F F F U U" << (entropy ? " F" : "") << "\nCOUNT 1 1 1 1 1"
       << (entropy ? " 1" : "") << "\nWIDTH " << project.cloud.size() << "\nHEIGHT 1\nPOINTS " << project.cloud.size()
       << "\nDATA ascii\n";
  for (std::size_t i = 0; i < project.cloud.size(); ++i) {
    const auto& q = project.cloud.points[i];
    text << q.x() << ' ' << q.y() << ' ' << q.z() << ' ' << project.labels.classes[i] << ' '
         << project.labels.instances[i];
    if (entropy) {
      text << ' ' << project.suggestions->entropy[i];
    }
    text << '\n';
  }
  std::ofstream(file, std::ios::binary | std::ios::trunc) << text.str();
}

/// Writes a seed: the folder's files joined with the separator after the mode byte.
void writeSeed(const std::filesystem::path& out, const std::string& name, char mode,
               const std::filesystem::path& folder, const std::vector<std::string>& names) {
  std::string bytes(1, mode);
  for (std::size_t i = 0; i < names.size(); ++i) {
    bytes +=
        (i == 0 ? "" : kSeparator) + (std::filesystem::exists(folder / names[i]) ? readWhole(folder / names[i]) : "");
  }
  std::ofstream(out / name, std::ios::binary) << bytes;
}

void writeSeeds(const std::filesystem::path& out) {
  std::filesystem::create_directories(out);
  const auto work = std::filesystem::temp_directory_path() / ("pomeseg-folder-seeds-" + std::to_string(::getpid()));
  std::filesystem::remove_all(work);
  core::CameraIntrinsics k;
  k.width = 8;
  k.height = 6;
  k.fx = k.fy = 6;
  k.cx = 4;
  k.cy = 3;
  k.depthScale = 0.001;
  {
    session::SessionWriter writer(work / "session", k);
    session::Frame f;
    f.info.index = 0;
    f.info.stamp = 1.0;
    f.info.joints = std::array<double, 7>{0, -1, 0, 2, 0, 0.5, 3};
    f.color = core::ImageRgb8(8, 6, 3, 90);
    f.depth = core::ImageU16(8, 6, 1, 800);
    f.labels = core::ImageU16(8, 6, 1, 2);
    f.reportedPose = core::Pose::Identity();
    writer.add(f);
    writer.finish();
  }
  checkSession(work / "session");  // the seed must be a valid session
  writeSeed(out, "session-one-frame", 0, work / "session", kSessionFiles);
  annotation::LabelProject project;
  for (int i = 0; i < 12; ++i) {
    project.cloud.points.emplace_back(0.01F * static_cast<float>(i), 0.0F, 1.0F);
  }
  project.labels = core::PointLabels::unlabelled(project.cloud.size());
  project.labels.classes[3] = 1;
  project.labels.instances[3] = 1;
  project.source = "fuzz seed";
  project.classes.entries = {{0, "unlabelled", {128, 128, 128}, false}, {1, "apple", {220, 40, 40}, true}};
  std::filesystem::create_directories(work / "project");
  // A fresh folder's first save is generation 1: the names the fuzzer's folder uses.
  annotation::writeLabelProject(work / "project" / "p.pomeseg", project);
  rewriteCloudAsAscii(work / "project" / "p.cloud.1.pcd", project);
  checkProject(work / "project");  // the seed must be a valid project
  writeSeed(out, "project-without-suggestions", 1, work / "project", kProjectFiles);
  project.suggestions = core::PointLabels::unlabelled(project.cloud.size());
  project.suggestions->entropy.assign(project.cloud.size(), 0.5F);
  std::filesystem::remove_all(work / "project");
  std::filesystem::create_directories(work / "project");
  annotation::writeLabelProject(work / "project" / "p.pomeseg", project);
  rewriteCloudAsAscii(work / "project" / "p.cloud.1.pcd", project);
  checkProject(work / "project");
  writeSeed(out, "project-with-suggestions", 1, work / "project", kProjectFiles);
  std::filesystem::remove_all(work);
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** /*argv*/) {
  fuzz::writeSeedsIfAsked(writeSeeds);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) {
    return 0;
  }
  const bool project = (data[0] & 1U) != 0;
  const std::vector<std::string> parts = splitParts(std::string(reinterpret_cast<const char*>(data) + 1, size - 1));
  const std::filesystem::path folder = writeFolder(parts, project ? kProjectFiles : kSessionFiles);
  expectValueOrInputError([&] { project ? checkProject(folder) : checkSession(folder); });
  return 0;
}
