// Board names on the command line, and detection on images that hold no board, a cut-off board or garbage.
#include "engine/calibration/calibration_board.h"

#include "engine/calibration/board_detection.h"
#include "engine/core/error.h"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace pomeseg::calibration
