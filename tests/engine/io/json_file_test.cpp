// Small JSON files: clear errors for missing, folder, oversized, malformed and overflowing input; atomic writes.
#include "engine/io/json_file.h"

#include "engine/core/error.h"
#include "tests/support/test_paths.h"

#include <gtest/gtest.h>

namespace pomeseg::io {
namespace {

void expectError(const std::function<void()>& f, const std::string& part) {
  try {
    f();
    ADD_FAILURE() << "no error, expected '" << part << "'";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

TEST(JsonFile, RoundTrip) {
  const test::TempDir dir;
  writeJsonFile(dir / "a.json", nlohmann::json{{"x", 1.5}, {"list", {1, 2, 3}}});
  const auto j = readJsonFile(dir / "a.json");
  EXPECT_DOUBLE_EQ(j.at("x").get<double>(), 1.5);
  EXPECT_EQ(j.at("list").size(), 3U);
}

TEST(JsonFile, BadInputGivesClearErrors) {
  const test::TempDir dir;
  expectError([&] { (void)readJsonFile(dir / "none.json"); }, "no such file");
  expectError([&] { (void)readJsonFile(dir.path()); }, "is a folder");
  test::writeFile(dir / "big.json", std::string(2048, ' ') + "{}");
  expectError([&] { (void)readJsonFile(dir / "big.json", 1024); }, "larger than");
  test::writeFile(dir / "trunc.json", R"({"a": [1, 2)");
  expectError([&] { (void)readJsonFile(dir / "trunc.json"); }, "not valid JSON");
  test::writeFile(dir / "empty.json", "");
  expectError([&] { (void)readJsonFile(dir / "empty.json"); }, "not valid JSON");
  test::writeFile(dir / "overflow.json", R"({"a": 1e400})");
  expectError([&] { (void)readJsonFile(dir / "overflow.json"); }, "not valid JSON");
  test::writeFile(dir / "nan.json", R"({"a": NaN})");
  expectError([&] { (void)readJsonFile(dir / "nan.json"); }, "not valid JSON");
  expectError([&] { writeJsonFile(dir / "no" / "folder" / "a.json", nlohmann::json::object()); }, "a.json");
}

TEST(JsonFile, AFailedWriteLeavesTheOldFile) {
  const test::TempDir dir;
  writeJsonFile(dir / "a.json", nlohmann::json{{"v", 1}});
  // A value nlohmann cannot serialise (invalid UTF-8) fails inside the write: the old file stays.
  EXPECT_ANY_THROW(writeJsonFile(dir / "a.json", nlohmann::json{{"v", std::string("\xff\xfe")}}));
  EXPECT_EQ(readJsonFile(dir / "a.json").at("v"), 1);
}

}  // namespace
}  // namespace pomeseg::io
