// Board names on the command line, and detection on images that hold no board, a cut-off board or garbage.
#include "engine/calibration/calibration_board.h"

#include "engine/calibration/board_detection.h"
#include "engine/core/error.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>
#if __has_include(<opencv2/aruco/charuco.hpp>)
#include <opencv2/aruco/charuco.hpp>
#define TEST_HAVE_ARUCO 1
#endif

namespace pomeseg::calibration {
namespace {

TEST(CalibrationBoard, ParsesChessboardAndCharucoNames) {
  const CalibrationBoard chess = parseCalibrationBoard("chessboard:9x6:0.03");
  EXPECT_EQ(chess.kind, CalibrationBoard::Kind::Chessboard);
  EXPECT_EQ(chess.cornersX(), 9);
  EXPECT_EQ(chess.cornersY(), 6);
  EXPECT_DOUBLE_EQ(chess.square, 0.03);
  ASSERT_EQ(chess.corners().size(), 54U);
  EXPECT_DOUBLE_EQ(chess.corners()[10].x(), 0.03) << "row by row: corner 10 is (1, 1)";
  EXPECT_DOUBLE_EQ(chess.corners()[10].y(), 0.03);
  EXPECT_EQ(parseCalibrationBoard(chess.describe()).describe(), chess.describe());
  const CalibrationBoard charuco = parseCalibrationBoard("charuco:7x5:0.04:0.03:DICT_5X5_100");
  EXPECT_EQ(charuco.kind, CalibrationBoard::Kind::Charuco);
  EXPECT_EQ(charuco.cornersX(), 6) << "ChArUco sizes count squares";
  EXPECT_EQ(charuco.dictionary, "DICT_5X5_100");
  EXPECT_EQ(parseCalibrationBoard("charuco:7x5:0.04:0.03").dictionary, "DICT_4X4_50");
}

TEST(CalibrationBoard, BadNamesSayWhatIsWrong) {
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"", "not a board"},
      {"chessboard", "not a board"},
      {"circles:9x6:0.03", "not a board"},
      {"chessboard:9x6", "not a board"},
      {"chessboard:9by6:0.03", "COLSxROWS"},
      {"chessboard:9x1:0.03", "ROWS"},
      {"chessboard:9x600:0.03", "ROWS"},
      {"chessboard:9x6:30", "not millimetres"},
      {"chessboard:9x6:abc", "metres"},
      {"chessboard:9x6:nan", "metres"},
      {"charuco:7x5:0.04:0.05", "smaller"},
      {"charuco:7x5:0.04:0.03:DICT_9X9_1", "dictionary"},
      {"charuco:2x5:0.04:0.03", "3x3"},
  };
  for (const auto& [text, part] : bad) {
    try {
      (void)parseCalibrationBoard(text);
      ADD_FAILURE() << "accepted '" << text << "'";
    } catch (const core::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << text << ": " << e.what();
      EXPECT_NE(std::string(e.what()).find("--board"), std::string::npos) << e.what();
    }
  }
}

TEST(BoardDetection, ImagesWithoutABoardGiveNothingAndBadImagesAreRefused) {
  const CalibrationBoard board = parseCalibrationBoard("chessboard:9x6:0.03");
  EXPECT_FALSE(detectBoard(core::ImageRgb8(640, 480, 3, 128), board).has_value()) << "a grey image";
  core::ImageRgb8 noise(640, 480, 3);
  std::uint32_t state = 1;
  for (auto& v : noise.data) {
    state = state * 1664525U + 1013904223U;
    v = static_cast<std::uint8_t>(state >> 24U);
  }
  EXPECT_FALSE(detectBoard(noise, board).has_value()) << "noise";
  EXPECT_FALSE(detectBoard(core::ImageRgb8(4, 4, 3, 0), board).has_value()) << "a tiny image";
  EXPECT_THROW((void)detectBoard(core::ImageRgb8{}, board), core::InputError) << "an empty image";
  EXPECT_THROW((void)detectBoard(core::ImageRgb8(640, 480, 1, 0), board), core::InputError) << "one channel";
}

#ifdef TEST_HAVE_ARUCO
TEST(BoardDetection, AChArUcoBoardSeenInPerspectiveGivesEveryCornerWhereItIs) {
  ASSERT_TRUE(charucoAvailable());
  const CalibrationBoard board = parseCalibrationBoard("charuco:7x5:0.04:0.03:DICT_4X4_50");
  // The board printed by OpenCV itself (2.5 px per mm: 700 x 500 px for 280 x 200 mm), then seen
  // by a camera at an angle (a homography onto a 640 x 480 image).
  const cv::Ptr<cv::aruco::Dictionary> dict = cv::aruco::getPredefinedDictionary(cv::aruco::DICT_4X4_50);
  const cv::Ptr<cv::aruco::CharucoBoard> charuco = cv::aruco::CharucoBoard::create(7, 5, 0.04F, 0.03F, dict);
  cv::Mat print;
  charuco->draw(cv::Size(700, 500), print, 0, 1);
  const std::vector<cv::Point2f> from = {{0, 0}, {700, 0}, {700, 500}, {0, 500}};
  const std::vector<cv::Point2f> to = {{90, 70}, {560, 100}, {590, 420}, {60, 380}};
  const cv::Mat h = cv::getPerspectiveTransform(from, to);
  cv::Mat seen;
  cv::warpPerspective(print, seen, h, cv::Size(640, 480), cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(90));
  cv::Mat rgb;
  cv::cvtColor(seen, rgb, cv::COLOR_GRAY2RGB);
  core::ImageRgb8 image(640, 480, 3);
  std::copy(rgb.datastart, rgb.dataend, image.data.begin());
  const auto found = detectBoard(image, board);
  ASSERT_TRUE(found.has_value());
  ASSERT_EQ(found->pixels.size(), 24U) << "(7 - 1) x (5 - 1) inner corners";
  // Where each corner is on the print (board metres at 2.5 px per mm, from the print's top-left corner in
  // OpenCV 4.6's board frame), through the homography.
  double worst = 0.0;
  for (std::size_t k = 0; k < found->pixels.size(); ++k) {
    const Eigen::Vector3d& p = found->points[k];
    std::vector<cv::Point2f> printed = {{static_cast<float>(p.x() * 2500.0), static_cast<float>(p.y() * 2500.0)}};
    std::vector<cv::Point2f> mapped;
    cv::perspectiveTransform(printed, mapped, h);
    worst = std::max(worst, std::hypot(mapped[0].x - found->pixels[k].x(), mapped[0].y - found->pixels[k].y()));
  }
  EXPECT_LT(worst, 1.0) << "px between a detected corner and where it is";
  // Half the board hidden: the markers still name the corners that remain.
  image = core::ImageRgb8(640, 480, 3);
  std::copy(rgb.datastart, rgb.dataend, image.data.begin());
  for (int v = 0; v < 480; ++v) {
    for (int u = 330; u < 640; ++u) {
      for (int c = 0; c < 3; ++c) {
        image.at(u, v, c) = 90;
      }
    }
  }
  const auto half = detectBoard(image, board);
  ASSERT_TRUE(half.has_value());
  EXPECT_GE(half->pixels.size(), 8U);
  EXPECT_LT(half->pixels.size(), 24U);
}
#endif

}  // namespace
}  // namespace pomeseg::calibration
