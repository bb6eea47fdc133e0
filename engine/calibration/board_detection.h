/// @brief detectBoard: a calibration board's corners in a colour image, in a fixed order from view to view.
#pragma once

#include "engine/calibration/calibration_board.h"
#include "engine/core/image.h"

#include <Eigen/Core>

#include <optional>
#include <vector>

namespace pomeseg::calibration {

/// The corners found in one image: pixel positions (sub-pixel, pixel centres at integers) and where each is on the
/// board (CalibrationBoard::corners() coordinates), pairwise.
struct BoardDetection {
  std::vector<Eigen::Vector2d> pixels;
  std::vector<Eigen::Vector3d> points;
};

/// Finds the board: a chessboard by OpenCV's findChessboardCorners refined by cornerSubPix, put in a fixed order (its
/// z axis into the board, the first corner beside a black outer square: with an even × odd number of squares the
/// order is unique, so every view names the same physical corner alike); a ChArUco board by its markers
/// (cv::aruco), which name every corner, so part of the board may be hidden (at least 6 corners). nullopt when the
/// board is not seen.
[[nodiscard]] std::optional<BoardDetection> detectBoard(const core::ImageRgb8& image, const CalibrationBoard& board);

/// Whether this build's OpenCV has the ArUco module (ChArUco boards).
[[nodiscard]] bool charucoAvailable();

}  // namespace pomeseg::calibration
