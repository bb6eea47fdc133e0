// Pascal VOC and COCO box files, and finding which annotation belongs to which image in the layouts annotation
// tools export; every kind of bad file refused with its name and the fault.
#include "engine/core/error.h"
#include "engine/io/box_annotations.h"
#include "engine/io/image_io.h"
#include "tests/support/test_paths.h"

#include <gtest/gtest.h>

namespace pomeseg::io {
namespace {

constexpr const char* kVoc = R"(<annotation>
  <folder>JPEGImages</folder><filename>tree.png</filename>
  <size><width>200</width><height>100</height><depth>3</depth></size>
  <object><name>apple</name><bndbox><xmin>121</xmin><ymin>41</ymin><xmax>151</xmax><ymax>81</ymax></bndbox></object>
  <object><name>leaf</name><bndbox><xmin>300</xmin><ymin>1</ymin><xmax>-4</xmax><ymax>10</ymax></bndbox></object>
</annotation>)";

constexpr const char* kCoco = R"({"images": [{"id": 7, "file_name": "a.png", "width": 200, "height": 100},
                                           {"id": 8, "file_name": "b.png", "width": 50, "height": 40}],
  "categories": [{"id": 1, "name": "apple"}, {"id": 2, "name": "leaf"}],
  "annotations": [{"id": 1, "image_id": 7, "category_id": 1, "bbox": [120, 40, 31, 41]},
                  {"id": 2, "image_id": 8, "category_id": 2, "bbox": [40.0, 30.0, 20, 20]}]})";

void expectError(const std::function<void()>& read, const std::string& file, const std::string& part) {
  try {
    read();
    ADD_FAILURE() << "accepted a bad file (expected: " << part << ")";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(file), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

TEST(VocBoxes, ReadsBoxesZeroBasedOrderedAndClipped) {
  const test::TempDir dir;
  test::writeFile(dir / "a.xml", kVoc);
  std::string image;
  const BoxAnnotation a = readVocBoxes(dir / "a.xml", &image);
  EXPECT_EQ(image, "tree.png");
  EXPECT_EQ(a.width, 200);
  EXPECT_EQ(a.height, 100);
  ASSERT_EQ(a.boxes.size(), 2U);
  EXPECT_EQ(a.boxes[0].label, "apple");
  EXPECT_EQ(a.boxes[0].x0, 120) << "VOC pixels are 1-based";
  EXPECT_EQ(a.boxes[0].y0, 40);
  EXPECT_EQ(a.boxes[0].x1, 150);
  EXPECT_EQ(a.boxes[0].y1, 80);
  EXPECT_EQ(a.boxes[1].x0, 0) << "ordered and clipped";
  EXPECT_EQ(a.boxes[1].x1, 199);
}

TEST(VocBoxes, BadFilesNameTheFileAndTheFault) {
  const test::TempDir dir;
  const auto bad = [&](const std::string& text, const std::string& part) {
    test::writeFile(dir / "bad.xml", text);
    expectError([&] { (void)readVocBoxes(dir / "bad.xml"); }, "bad.xml", part);
  };
  bad("", "XML");
  bad(std::string(kVoc).substr(0, 150), "XML");  // truncated
  bad("<root/>", "<annotation>");
  bad("<annotation><object/></annotation>", "<size>");
  bad("<annotation><size><width>0</width><height>5</height></size></annotation>", "positive");
  bad("<annotation><size><width>nan</width><height>5</height></size></annotation>", "finite");
  bad("<annotation><size><width>9</width><height>5</height></size><object><name>a</name></object></annotation>",
      "<bndbox>");
  bad("<annotation><size><width>9</width><height>5</height></size><object><bndbox><xmin>1</xmin><ymin>1</ymin>"
      "<xmax>1e300</xmax><ymax>2</ymax></bndbox></object></annotation>",
      "<xmax>");
  expectError([&] { (void)readVocBoxes(dir / "missing.xml"); }, "missing.xml", "missing.xml");
}

TEST(CocoBoxes, ReadsEveryImageWithItsBoxesAndCategoryNames) {
  const test::TempDir dir;
  test::writeFile(dir / "coco.json", kCoco);
  const auto images = readCocoBoxes(dir / "coco.json");
  ASSERT_EQ(images.size(), 2U);
  EXPECT_EQ(images[0].fileName, "a.png");
  ASSERT_EQ(images[0].boxes.boxes.size(), 1U);
  const auto& b = images[0].boxes.boxes[0];
  EXPECT_EQ(b.label, "apple");
  EXPECT_EQ(b.x0, 120);
  EXPECT_EQ(b.x1, 150) << "x + w - 1";
  EXPECT_EQ(b.y1, 80);
  ASSERT_EQ(images[1].boxes.boxes.size(), 1U);
  EXPECT_EQ(images[1].boxes.boxes[0].label, "leaf");
  EXPECT_EQ(images[1].boxes.boxes[0].x1, 49) << "clipped to the 50 px image";
}

TEST(CocoBoxes, BadFilesNameTheFileAndTheEntry) {
  const test::TempDir dir;
  const auto bad = [&](const std::string& text, const std::string& part) {
    test::writeFile(dir / "bad.json", text);
    expectError([&] { (void)readCocoBoxes(dir / "bad.json"); }, "bad.json", part);
  };
  bad("", "JSON");
  bad(std::string(kCoco).substr(0, 100), "JSON");
  bad(R"({"images": []})", "annotations");
  bad(R"({"images": [{"id": 1}], "annotations": []})", "images[0]");
  // Sizes out of range are refused, not narrowed (4294967297 would have wrapped to a 1 px wide image).
  bad(R"({"images": [{"id": 1, "file_name": "a", "width": 4294967297, "height": 4}], "annotations": []})", "width");
  bad(R"({"images": [{"id": 1, "file_name": "a", "width": 4, "height": -4}], "annotations": []})", "height");
  bad(R"({"images": [{"id": 1, "file_name": "a", "width": 4.5, "height": 4}], "annotations": []})", "width");
  bad(R"({"images": [{"id": 1, "file_name": "a", "width": 1e300, "height": 4}], "annotations": []})", "width");
  bad(R"({"images": [{"id": 1, "file_name": "a", "width": 4, "height": 18446744073709551615}], "annotations": []})",
      "height");
  bad(R"({"images": [{"id": 1, "file_name": "a", "width": 4, "height": 4}, {"id": 1, "file_name": "b", "width": 4,
      "height": 4}], "annotations": []})",
      "twice");
  bad(R"({"images": [{"id": 1, "file_name": "a", "width": 4, "height": 4}],
      "annotations": [{"image_id": 2, "bbox": [0, 0, 1, 1]}]})",
      "image_id");
  bad(R"({"images": [{"id": 1, "file_name": "a", "width": 4, "height": 4}],
      "annotations": [{"image_id": 1, "bbox": [0, 0, "w", 1]}]})",
      "finite");
  bad(R"({"images": [{"id": 1, "file_name": "a", "width": 4, "height": 4}],
      "annotations": [{"image_id": 1, "bbox": [0, 0, 0, 1]}]})",
      "no area");
  bad(R"({"images": [{"id": 1, "file_name": "a", "width": 4, "height": 4}], "categories": [],
      "annotations": [{"image_id": 1, "category_id": 3, "bbox": [0, 0, 1, 1]}]})",
      "category_id");
}

void writeImage(const std::filesystem::path& path) {
  std::filesystem::create_directories(path.parent_path());
  writeColorPng(path, core::ImageRgb8(8, 6, 3, 100));
}

TEST(AnnotatedImages, FindsSuperviselyVocAndCocoLayoutsAndNamesWhatHasNoImage) {
  const test::TempDir dir;
  // Supervisely beside its image, and Supervisely's project layout (ann/X.png.json, img/X.png).
  writeImage(dir / "s" / "P1.png");
  test::writeFile(dir / "s" / "P1.json", R"({"size": {"width": 8, "height": 6}, "objects": []})");
  writeImage(dir / "project" / "img" / "t.png");
  std::filesystem::create_directories(dir / "project" / "ann");
  test::writeFile(dir / "project" / "ann" / "t.png.json", R"({"size": {"width": 8, "height": 6}, "objects": []})");
  // VOC: Annotations/ beside JPEGImages/.
  writeImage(dir / "voc" / "JPEGImages" / "tree.png");
  std::filesystem::create_directories(dir / "voc" / "Annotations");
  test::writeFile(dir / "voc" / "Annotations" / "x.xml", kVoc);
  // COCO with its images in images/, one of them missing.
  writeImage(dir / "coco" / "images" / "a.png");
  test::writeFile(dir / "coco" / "coco.json", kCoco);
  // Neither: other JSON files are not annotations.
  test::writeFile(dir / "s" / "meta.json", R"({"name": "not an annotation"})");

  std::vector<std::string> skipped;
  const auto found = findAnnotatedImages(dir.path(), &skipped);
  std::vector<std::string> images;
  for (const auto& a : found) {
    images.push_back(a.image.lexically_relative(dir.path()).string());
  }
  EXPECT_EQ(images, (std::vector<std::string>{"coco/images/a.png", "project/img/t.png", "s/P1.png",
                                              "voc/JPEGImages/tree.png"}));
  ASSERT_EQ(skipped.size(), 1U);
  EXPECT_NE(skipped[0].find("b.png"), std::string::npos) << skipped[0];
  // The image, checked against the size its annotation states (the Supervisely file says 8 x 6, as written).
  const auto p1 =
      std::find_if(found.begin(), found.end(), [](const auto& a) { return a.image.filename() == "P1.png"; });
  ASSERT_NE(p1, found.end());
  EXPECT_EQ(readAnnotatedImage(*p1).width, 8);
  AnnotatedImage resized = *p1;
  resized.boxes.height = 7;
  expectError([&] { (void)readAnnotatedImage(resized); }, "P1.json", "8x7");
  // One file on its own.
  EXPECT_EQ(findAnnotatedImages(dir / "voc" / "Annotations" / "x.xml").size(), 1U);
  expectError([&] { (void)findAnnotatedImages(dir / "nowhere"); }, "nowhere", "no such");
  // A malformed annotation is an error, not a silent skip.
  test::writeFile(dir / "voc" / "Annotations" / "y.xml", "<annotation><size>");
  expectError([&] { (void)findAnnotatedImages(dir.path()); }, "y.xml", "XML");
}

}  // namespace
}  // namespace pomeseg::io
