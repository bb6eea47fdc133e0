#include "widgets/view/view_defaults.h"

#include "tests/support/test_paths.h"

#include <gtest/gtest.h>

namespace pomeseg::test {
namespace {

using widgets::loadViewDefaults;

TEST(ViewDefaults, TheBundledDefaultsLoadCleanly) {
  const auto defaults = loadViewDefaults(QStringLiteral(":/pomeseg/config/default.json"));
  EXPECT_TRUE(defaults.problems.isEmpty()) << defaults.problems.toStdString();
  EXPECT_DOUBLE_EQ(defaults.pointSize, 2.0);
  EXPECT_EQ(defaults.levelOfDetailPoints, 200'000U);
}

TEST(ViewDefaults, MissingOrMalformedFilesFallBackAndSaySo) {
  TempDir dir;
  auto defaults = loadViewDefaults(QString::fromStdString((dir / "none.json").string()));
  EXPECT_TRUE(defaults.problems.contains(QStringLiteral("cannot open")));
  EXPECT_DOUBLE_EQ(defaults.pointSize, 2.0);

  writeFile(dir / "bad.json", "{\"view\": {\"point_size\": ");
  defaults = loadViewDefaults(QString::fromStdString((dir / "bad.json").string()));
  EXPECT_FALSE(defaults.problems.isEmpty());

  writeFile(dir / "range.json",
            R"({"view": {"point_size": 500, "color_mode": "height", "background_top": "#ff0000"}})");
  defaults = loadViewDefaults(QString::fromStdString((dir / "range.json").string()));
  EXPECT_TRUE(defaults.problems.contains(QStringLiteral("point_size")));
  EXPECT_DOUBLE_EQ(defaults.pointSize, 2.0);
  EXPECT_EQ(defaults.colorMode, widgets::ColorMode::Height);
  EXPECT_EQ(defaults.backgroundTop, QColor(255, 0, 0));
}

}  // namespace
}  // namespace pomeseg::test
