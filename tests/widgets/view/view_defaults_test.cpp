#include "widgets/view/view_defaults.h"

#include "tests/support/test_paths.h"

#include <gtest/gtest.h>

namespace pomeseg::test {
namespace {

using widgets::loadViewDefaults;

TEST(ViewDefaults, TheBundledDefaultsLoadCleanly) {
  QString error;
  const auto defaults = loadViewDefaults(QStringLiteral(":/pomeseg/config/default.json"), &error);
  EXPECT_TRUE(error.isEmpty()) << error.toStdString();
  EXPECT_DOUBLE_EQ(defaults.pointSize, 2.0);
  EXPECT_EQ(defaults.levelOfDetailPoints, 200'000U);
}

TEST(ViewDefaults, MissingOrMalformedFilesFallBackAndSaySo) {
  TempDir dir;
  QString error;
  auto defaults = loadViewDefaults(QString::fromStdString((dir / "none.json").string()), &error);
  EXPECT_TRUE(error.contains(QStringLiteral("cannot open")));
  EXPECT_DOUBLE_EQ(defaults.pointSize, 2.0);

  writeFile(dir / "bad.json", "{\"view\": {\"point_size\": ");
  defaults = loadViewDefaults(QString::fromStdString((dir / "bad.json").string()), &error);
  EXPECT_FALSE(error.isEmpty());

  writeFile(dir / "range.json",
            R"({"view": {"point_size": 500, "color_mode": "height", "background_top": "#ff0000"}})");
  defaults = loadViewDefaults(QString::fromStdString((dir / "range.json").string()), &error);
  EXPECT_TRUE(error.contains(QStringLiteral("point_size")));
  EXPECT_DOUBLE_EQ(defaults.pointSize, 2.0);
  EXPECT_EQ(defaults.colorMode, widgets::ColorMode::Height);
  EXPECT_EQ(defaults.backgroundTop, QColor(255, 0, 0));
}

}  // namespace
}  // namespace pomeseg::test
