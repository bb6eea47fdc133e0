// Supervisely box files: boxes, their classes and ids read back; every kind of bad file refused with its name.
#include "engine/io/box_annotations.h"

#include "engine/core/error.h"
#include "tests/support/test_paths.h"

#include <gtest/gtest.h>

namespace pomeseg::io {
namespace {

constexpr const char* kTwoBoxes = R"({"description": "", "tags": [], "size": {"height": 100, "width": 200},
  "objects": [
    {"classTitle": "apple_manual_annot", "description": "9", "geometryType": "rectangle",
     "points": {"exterior": [[150, 80], [120, 40]], "interior": []}},
    {"classTitle": "TB_manual_annot", "geometryType": "rectangle", "points": {"exterior": [[-5, 10], [250.4, 20]]}},
    {"classTitle": "tree", "geometryType": "polygon", "points": {"exterior": [[1, 1], [2, 2], [3, 1]]}}
  ]})";

BoxAnnotation readText(const test::TempDir& dir, const std::string& text) {
  test::writeFile(dir / "a.json", text);
  return readSuperviselyBoxes(dir / "a.json");
}

TEST(SuperviselyBoxes, ReadsRectanglesOrderedAndClippedAndSkipsOtherGeometry) {
  const test::TempDir dir;
  const BoxAnnotation a = readText(dir, kTwoBoxes);
  EXPECT_EQ(a.width, 200);
  EXPECT_EQ(a.height, 100);
  ASSERT_EQ(a.boxes.size(), 2U) << "the polygon is skipped";
  EXPECT_EQ(a.boxes[0].label, "apple_manual_annot");
  EXPECT_EQ(a.boxes[0].description, "9");
  EXPECT_EQ(a.boxes[0].x0, 120);
  EXPECT_EQ(a.boxes[0].x1, 150);
  EXPECT_EQ(a.boxes[0].y0, 40);
  EXPECT_EQ(a.boxes[0].y1, 80);
  EXPECT_EQ(a.boxes[1].x0, 0) << "clipped to the image";
  EXPECT_EQ(a.boxes[1].x1, 199);
  EXPECT_TRUE(a.boxes[1].description.empty());
}

TEST(SuperviselyBoxes, AnImageWithoutObjectsHasNoBoxes) {
  const test::TempDir dir;
  EXPECT_TRUE(readText(dir, R"({"size": {"height": 10, "width": 10}})").boxes.empty());
  EXPECT_TRUE(readText(dir, R"({"size": {"height": 10, "width": 10}, "objects": []})").boxes.empty());
}

TEST(SuperviselyBoxes, BadFilesNameTheFileAndTheFault) {
  const test::TempDir dir;
  const auto expectError = [&](const std::string& text, const std::string& part) {
    try {
      (void)readText(dir, text);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const core::InputError& e) {
      EXPECT_NE(std::string(e.what()).find("a.json"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  expectError("", "JSON");
  expectError(std::string(kTwoBoxes).substr(0, 120), "JSON");  // truncated
  expectError("[1, 2]", "size");
  expectError(R"({"size": {"height": 0, "width": 10}})", "height");
  // Out of range is refused, not narrowed: get<int>() of 4294967297 wrapped to a 1 px wide image.
  expectError(R"({"size": {"height": 10, "width": 4294967297}})", "width");
  expectError(R"({"size": {"height": 10.5, "width": 10}})", "height");
  expectError(R"({"size": {"height": 10, "width": 10}, "objects": {}})", "array");
  expectError(R"({"size": {"height": 10, "width": 10}, "objects": [{"geometryType": "rectangle"}]})", "object 0");
  expectError(R"({"size": {"height": 10, "width": 10}, "objects": [{"geometryType": "rectangle",
              "points": {"exterior": [[1, 1]]}}]})",
              "two corners");
  expectError(R"({"size": {"height": 10, "width": 10}, "objects": [{"geometryType": "rectangle",
              "points": {"exterior": [[1, "x"], [2, 2]]}}]})",
              "finite");
  expectError(R"({"size": {"height": 10, "width": 10}, "objects": [{"geometryType": "rectangle",
              "points": {"exterior": [[1, 1e300], [2, 2]]}}]})",
              "finite");
  try {
    (void)readSuperviselyBoxes(dir / "missing.json");
    ADD_FAILURE() << "a missing file was read";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("missing.json"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace pomeseg::io
