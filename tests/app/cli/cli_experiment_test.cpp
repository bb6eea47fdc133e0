// pomeseg-cli experiment fig4 / fig5: small grids write their CSV and PNG plots with real figures.
#include "tests/app/cli/cli_test_helpers.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>
#include <map>
#include <sstream>

namespace pomeseg::test {
namespace {

std::vector<std::vector<std::string>> readCsv(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> row;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) {
      row.push_back(cell);
    }
    rows.push_back(row);
  }
  return rows;
}

void expectPng(const std::filesystem::path& path) {
  const std::string bytes = readFile(path);
  ASSERT_GT(bytes.size(), 2000U) << path;
  EXPECT_EQ(bytes.substr(1, 3), "PNG") << path;
}

TEST(CliExperiment, Fig4WritesApplesFoundPerViewForBothRules) {
  TempDir dir;
  const ProcessResult r = runCli({"experiment", "fig4", "--out", (dir / "fig4").string(), "--presets", "trellis-demo",
                                  "--seeds", "1", "--views", "2", "--sweeps", "20", "--json"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["curves"].size(), 2U);
  for (const auto& c : j["curves"]) {
    ASSERT_EQ(c["mean_found"].size(), 2U);
    EXPECT_GT(c["mean_found"][0].get<double>(), 0.0) << c;
    EXPECT_GE(c["mean_found"][1].get<double>(), c["mean_found"][0].get<double>() - 1.0) << c;
  }
  const auto rows = readCsv(dir / "fig4" / "fig4.csv");
  ASSERT_EQ(rows.size(), 1U + 2U * 2U);  // header + 2 rules x 2 view counts
  EXPECT_EQ(rows[0][0], "preset");
  EXPECT_EQ(rows[1][0], "trellis-demo");
  expectPng(dir / "fig4" / "fig4_trellis-demo.png");
}

TEST(CliExperiment, Fig5WritesPartsAndTimePerSampleOverTheGrid) {
  TempDir dir;
  const ProcessResult r =
      runCli({"experiment", "fig5", "--out", (dir / "fig5").string(), "--views", "2", "--sweeps", "8",
              "--voxel-resolutions", "0.004", "0.008", "--seed-resolutions", "0.02", "0.04", "--json"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto rows = readCsv(dir / "fig5" / "fig5.csv");
  ASSERT_EQ(rows.size(), 5U);
  std::map<std::pair<std::string, std::string>, double> parts;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    parts[{rows[i][0], rows[i][1]}] = std::stod(rows[i][2]);
    EXPECT_GT(std::stod(rows[i][4]), 0.0) << "ms per sample";
  }
  // Bigger seeds give fewer parts (the paper's Fig. 5a trend).
  const double small = parts[{"0.004", "0.02"}];
  const double large = parts[{"0.004", "0.04"}];
  EXPECT_GT(small, large);
  expectPng(dir / "fig5" / "fig5_parts.png");
  expectPng(dir / "fig5" / "fig5_time.png");
}

TEST(CliExperiment, BadArgumentsAreOneLine) {
  TempDir dir;
  expectCliError({"experiment", "fig6", "--out", dir.path().string()}, {});
  expectCliError({"experiment", "fig4", "--out", dir.path().string(), "--views", "0"}, {"--views"});
  std::ofstream(dir / "file").put('x');
  expectCliError({"experiment", "fig5", "--out", (dir / "file").string()}, {"cannot create the output folder"});
}

}  // namespace
}  // namespace pomeseg::test
