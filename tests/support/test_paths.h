/// @brief Where tests find real sensor data, the build's programs and a scratch folder.
#pragma once

#include <filesystem>
#include <string>

namespace pomeseg::test {

/// `relative` under the repository's tests/data (real sensor captures, see tests/data/README.md).
/// Throws std::runtime_error naming the file when it is missing, so the test fails at once.
[[nodiscard]] std::filesystem::path testData(const std::string& relative);

/// A program built by this project (bin/ of the build tree), e.g. "pomeseg-cli".
[[nodiscard]] std::filesystem::path program(const std::string& name);

/// Folder for failing images and other artefacts worth inspecting after a failed run.
[[nodiscard]] std::filesystem::path failureArtifacts();

/// The source tree's datasets/ folder (scene presets).
[[nodiscard]] std::filesystem::path datasets();

/// The source tree's tests/ folder (baselines live below it).
[[nodiscard]] std::filesystem::path testsSource();

/// A fresh, empty temporary folder removed when the object dies.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }
  [[nodiscard]] std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

/// Writes `bytes` to `path` (binary), replacing it.
void writeFile(const std::filesystem::path& path, const std::string& bytes);
/// Reads a whole file; throws std::runtime_error when it cannot be opened.
[[nodiscard]] std::string readFile(const std::filesystem::path& path);
/// Copies the first `bytes` bytes of `from` to `to` (a truncated copy).
void copyTruncated(const std::filesystem::path& from, const std::filesystem::path& to, std::uintmax_t bytes);

}  // namespace pomeseg::test
