/// @brief CalibrationBoard: a printed calibration target (chessboard or ChArUco) as named on the command line.
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

namespace pomeseg::calibration {

/// A board as `pomeseg-cli calibrate hand-eye --board` names it:
/// - "chessboard:COLSxROWS:SQUARE": COLS × ROWS *inner* corners (OpenCV's and ROS camera_calibration's pattern
///   size; a board of 10 × 7 squares is 9x6), SQUARE metres per square;
/// - "charuco:COLSxROWS:SQUARE:MARKER[:DICTIONARY]": COLS × ROWS *squares*, markers of MARKER metres from the ArUco
///   dictionary (DICT_4X4_50 by default; DICT_4X4_50 … DICT_7X7_1000, DICT_ARUCO_ORIGINAL).
/// Board coordinates: corner (i, j) (i along a row, j down the rows) at (i·SQUARE, j·SQUARE, 0), z into the board.
struct CalibrationBoard {
  enum class Kind { Chessboard, Charuco };
  Kind kind = Kind::Chessboard;
  int columns = 9;  ///< chessboard: inner corners per row; ChArUco: squares per row
  int rows = 6;
  double square = 0.03;  ///< m
  double marker = 0.0;   ///< ChArUco marker side, m
  std::string dictionary = "DICT_4X4_50";

  /// Inner corners per row and per column (for ChArUco, squares − 1).
  [[nodiscard]] int cornersX() const { return kind == Kind::Chessboard ? columns : columns - 1; }
  [[nodiscard]] int cornersY() const { return kind == Kind::Chessboard ? rows : rows - 1; }
  /// Every inner corner in board coordinates, row by row (the ChArUco corner ids' order).
  [[nodiscard]] std::vector<Eigen::Vector3d> corners() const;
  /// The text form, parseable by parseCalibrationBoard.
  [[nodiscard]] std::string describe() const;
};

/// The ArUco dictionaries a ChArUco board may use, in OpenCV's cv::aruco::PREDEFINED_DICTIONARY_NAME order.
[[nodiscard]] const std::vector<std::string>& arucoDictionaries();

/// Parses the --board text. Throws core::InputError naming `option` and what is wrong (unknown kind, sizes below 2
/// corners or above 100, a square outside 1 mm .. 0.5 m, a marker not smaller than the square, an unknown dictionary).
[[nodiscard]] CalibrationBoard parseCalibrationBoard(const std::string& text, const std::string& option = "--board");

}  // namespace pomeseg::calibration
