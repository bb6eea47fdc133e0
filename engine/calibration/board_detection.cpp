#include "engine/calibration/board_detection.h"

#include "engine/core/error.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#if __has_include(<opencv2/aruco/charuco.hpp>)
#include <opencv2/aruco/charuco.hpp>
#define POMESEG_HAVE_ARUCO 1
#endif

#include <algorithm>

namespace pomeseg::calibration {
namespace {

cv::Mat grey(const core::ImageRgb8& image) {
  if (image.empty() || image.channels != 3) {
    throw core::InputError("calibration image", "expected an RGB image");
  }
  const cv::Mat rgb(image.height, image.width, CV_8UC3, const_cast<std::uint8_t*>(image.data.data()));
  cv::Mat out;
  cv::cvtColor(rgb, out, cv::COLOR_RGB2GRAY);
  return out;
}

/// Mean intensity in a small window around `p` (or -1 outside the image).
double meanAround(const cv::Mat& image, const cv::Point2f& p, int half) {
  const cv::Rect window(static_cast<int>(std::lround(p.x)) - half, static_cast<int>(std::lround(p.y)) - half,
                        2 * half + 1, 2 * half + 1);
  if ((window & cv::Rect(0, 0, image.cols, image.rows)) != window) {
    return -1.0;
  }
  return cv::mean(image(window))[0];
}

/// Puts OpenCV's corner list (cornersX per row) in the board's order: rows and columns turned so that the corner
/// grid is right-handed in the image (board z into the board) and the first corner's outer square is black.
void canonicalOrder(std::vector<cv::Point2f>& corners, int cornersX, int cornersY, const cv::Mat& image) {
  const auto at = [&](int i, int j) -> cv::Point2f& { return corners[static_cast<std::size_t>(j) * cornersX + i]; };
  const cv::Point2f dx = at(1, 0) - at(0, 0);
  const cv::Point2f dy = at(0, 1) - at(0, 0);
  if (dx.x * dy.y - dx.y * dy.x < 0.F) {  // left-handed in the image (y down): reverse the rows
    for (int j = 0; j < cornersY / 2; ++j) {
      for (int i = 0; i < cornersX; ++i) {
        std::swap(at(i, j), at(i, cornersY - 1 - j));
      }
    }
  }
  const cv::Point2f ex = at(1, 0) - at(0, 0);
  const cv::Point2f ey = at(0, 1) - at(0, 0);
  const int half = std::max(1, static_cast<int>(0.15F * std::min(cv::norm(ex), cv::norm(ey))));
  const double outer = meanAround(image, at(0, 0) - 0.5F * ex - 0.5F * ey, half);   // the corner square
  const double beside = meanAround(image, at(0, 0) + 0.5F * ex - 0.5F * ey, half);  // its neighbour (other colour)
  if (outer >= 0.0 && beside >= 0.0 && outer > beside) {
    std::reverse(corners.begin(), corners.end());  // a half turn: the first corner is the other end's
  }
}

std::optional<BoardDetection> detectChessboard(const cv::Mat& image, const CalibrationBoard& board) {
  const cv::Size pattern(board.cornersX(), board.cornersY());
  std::vector<cv::Point2f> corners;
  if (image.cols < 32 || image.rows < 32 ||
      !cv::findChessboardCorners(
          image, pattern, corners,
          cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE | cv::CALIB_CB_FAST_CHECK)) {
    return std::nullopt;
  }
  cv::cornerSubPix(image, corners, cv::Size(5, 5), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 50, 0.001));
  canonicalOrder(corners, board.cornersX(), board.cornersY(), image);
  BoardDetection out;
  out.points = board.corners();
  for (const auto& c : corners) {
    out.pixels.emplace_back(c.x, c.y);
  }
  return out;
}

#ifdef POMESEG_HAVE_ARUCO
std::optional<BoardDetection> detectCharuco(const cv::Mat& image, const CalibrationBoard& board) {
  const auto& names = arucoDictionaries();
  const auto found = std::find(names.begin(), names.end(), board.dictionary);
  const int dictionary = found == names.end() ? -1 : static_cast<int>(found - names.begin());
  if (dictionary < 0) {
    throw core::InputError("--board", "unknown ArUco dictionary '" + board.dictionary + "'");
  }
  const cv::Ptr<cv::aruco::Dictionary> dict =
      cv::aruco::getPredefinedDictionary(static_cast<cv::aruco::PREDEFINED_DICTIONARY_NAME>(dictionary));
  const cv::Ptr<cv::aruco::CharucoBoard> charuco = cv::aruco::CharucoBoard::create(
      board.columns, board.rows, static_cast<float>(board.square), static_cast<float>(board.marker), dict);
  std::vector<std::vector<cv::Point2f>> markers;
  std::vector<int> markerIds;
  if (image.cols < 32 || image.rows < 32) {
    return std::nullopt;
  }
  cv::aruco::detectMarkers(image, dict, markers, markerIds);
  if (markerIds.empty()) {
    return std::nullopt;
  }
  std::vector<cv::Point2f> corners;
  std::vector<int> ids;
  cv::aruco::interpolateCornersCharuco(markers, markerIds, image, charuco, corners, ids);
  if (ids.size() < 6) {
    return std::nullopt;
  }
  BoardDetection out;
  for (std::size_t k = 0; k < ids.size(); ++k) {
    const cv::Point3f& p = charuco->chessboardCorners.at(static_cast<std::size_t>(ids[k]));
    out.pixels.emplace_back(corners[k].x, corners[k].y);
    out.points.emplace_back(p.x, p.y, p.z);
  }
  return out;
}
#endif

}  // namespace

bool charucoAvailable() {
#ifdef POMESEG_HAVE_ARUCO
  return true;
#else
  return false;
#endif
}

std::optional<BoardDetection> detectBoard(const core::ImageRgb8& image, const CalibrationBoard& board) {
  const cv::Mat g = grey(image);
  if (board.kind == CalibrationBoard::Kind::Chessboard) {
    return detectChessboard(g, board);
  }
#ifdef POMESEG_HAVE_ARUCO
  return detectCharuco(g, board);
#else
  throw core::InputError("--board",
                         "this build's OpenCV has no ArUco module (libopencv-contrib-dev): ChArUco boards "
                         "cannot be detected; use a chessboard");
#endif
}

}  // namespace pomeseg::calibration
