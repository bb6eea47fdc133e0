#include "tests/support/test_paths.h"

#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>

namespace pomeseg::test {

std::filesystem::path testData(const std::string& relative) {
  const auto path = std::filesystem::path(POMESEG_TEST_DATA_DIR) / relative;
  if (!std::filesystem::exists(path)) {
    throw std::runtime_error("test data file missing: " + path.string() + " (see tests/data/README.md)");
  }
  return path;
}

std::filesystem::path program(const std::string& name) {
  return std::filesystem::path(POMESEG_BINARY_DIR) / "bin" / name;
}

std::filesystem::path failureArtifacts() {
  const auto dir = std::filesystem::path(POMESEG_BINARY_DIR) / "test-failures";
  std::filesystem::create_directories(dir);
  return dir;
}

std::filesystem::path testsSource() {
  return POMESEG_TESTS_SOURCE_DIR;
}

std::filesystem::path datasets() {
  return std::filesystem::path(POMESEG_TESTS_SOURCE_DIR).parent_path() / "datasets";
}

TempDir::TempDir() {
  std::random_device device;
  const auto base = std::filesystem::temp_directory_path();
  for (int attempt = 0; attempt < 100; ++attempt) {
    const auto candidate = base / ("pomeseg-test-" + std::to_string(device()));
    if (std::filesystem::create_directory(candidate)) {
      path_ = candidate;
      return;
    }
  }
  throw std::runtime_error("cannot create a temporary folder");
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

void writeFile(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) {
    throw std::runtime_error("cannot write " + path.string());
  }
}

std::string readFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw std::runtime_error("cannot read " + path.string());
  }
  std::ostringstream content;
  content << in.rdbuf();
  return content.str();
}

void copyTruncated(const std::filesystem::path& from, const std::filesystem::path& to, std::uintmax_t bytes) {
  writeFile(to, readFile(from).substr(0, bytes));
}

}  // namespace pomeseg::test
