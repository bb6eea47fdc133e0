#include "engine/calibration/calibration_board.h"

#include "engine/core/error.h"

#include <algorithm>
#include <charconv>
#include <sstream>

namespace pomeseg::calibration {
namespace {

std::vector<std::string> split(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(text);
  while (std::getline(in, part, separator)) {
    parts.push_back(part);
  }
  return parts;
}

int parseCount(const std::string& text, const std::string& option, const std::string& what) {
  int value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size() || value < 2 || value > 100) {
    throw core::InputError(option, what + " must be a whole number from 2 to 100, got '" + text + "'");
  }
  return value;
}

double parseLength(const std::string& text, const std::string& option, const std::string& what) {
  double value = 0.0;
  try {
    std::size_t used = 0;
    value = std::stod(text, &used);
    if (used != text.size()) {
      throw std::invalid_argument(text);
    }
  } catch (const std::exception&) {
    throw core::InputError(option, what + " must be a length in metres, got '" + text + "'");
  }
  if (!(value >= 0.001 && value <= 0.5)) {
    throw core::InputError(option,
                           what + " must be within 0.001 .. 0.5 m (metres, not millimetres), got '" + text + "'");
  }
  return value;
}

}  // namespace

const std::vector<std::string>& arucoDictionaries() {
  static const std::vector<std::string> names = {
      "DICT_4X4_50",  "DICT_4X4_100",  "DICT_4X4_250", "DICT_4X4_1000", "DICT_5X5_50",        "DICT_5X5_100",
      "DICT_5X5_250", "DICT_5X5_1000", "DICT_6X6_50",  "DICT_6X6_100",  "DICT_6X6_250",       "DICT_6X6_1000",
      "DICT_7X7_50",  "DICT_7X7_100",  "DICT_7X7_250", "DICT_7X7_1000", "DICT_ARUCO_ORIGINAL"};
  return names;
}

std::vector<Eigen::Vector3d> CalibrationBoard::corners() const {
  std::vector<Eigen::Vector3d> out;
  out.reserve(static_cast<std::size_t>(cornersX()) * cornersY());
  for (int j = 0; j < cornersY(); ++j) {
    for (int i = 0; i < cornersX(); ++i) {
      out.emplace_back(i * square, j * square, 0.0);
    }
  }
  return out;
}

std::string CalibrationBoard::describe() const {
  std::ostringstream out;
  out << (kind == Kind::Chessboard ? "chessboard:" : "charuco:") << columns << 'x' << rows << ':' << square;
  if (kind == Kind::Charuco) {
    out << ':' << marker << ':' << dictionary;
  }
  return out.str();
}

CalibrationBoard parseCalibrationBoard(const std::string& text, const std::string& option) {
  const std::vector<std::string> parts = split(text, ':');
  const std::string usage = " (chessboard:COLSxROWS:SQUARE or charuco:COLSxROWS:SQUARE:MARKER[:DICTIONARY])";
  if (parts.size() < 3) {
    throw core::InputError(option, "'" + text + "' is not a board" + usage);
  }
  CalibrationBoard board;
  if (parts[0] == "chessboard" && parts.size() == 3) {
    board.kind = CalibrationBoard::Kind::Chessboard;
  } else if (parts[0] == "charuco" && (parts.size() == 4 || parts.size() == 5)) {
    board.kind = CalibrationBoard::Kind::Charuco;
  } else {
    throw core::InputError(option, "'" + text + "' is not a board" + usage);
  }
  const std::vector<std::string> size = split(parts[1], 'x');
  if (size.size() != 2) {
    throw core::InputError(option, "the size must be COLSxROWS, got '" + parts[1] + "'");
  }
  board.columns = parseCount(size[0], option, "COLS");
  board.rows = parseCount(size[1], option, "ROWS");
  board.square = parseLength(parts[2], option, "SQUARE");
  if (board.kind == CalibrationBoard::Kind::Charuco) {
    if (board.columns < 3 || board.rows < 3) {
      throw core::InputError(option, "a ChArUco board needs at least 3x3 squares");
    }
    board.marker = parseLength(parts[3], option, "MARKER");
    if (board.marker >= board.square) {
      throw core::InputError(option, "MARKER must be smaller than SQUARE");
    }
    if (parts.size() == 5) {
      board.dictionary = parts[4];
      const auto& known = arucoDictionaries();
      if (std::find(known.begin(), known.end(), board.dictionary) == known.end()) {
        throw core::InputError(option, "unknown ArUco dictionary '" + board.dictionary +
                                           "' (DICT_4X4_50 .. DICT_7X7_1000, DICT_ARUCO_ORIGINAL)");
      }
    }
  }
  return board;
}

}  // namespace pomeseg::calibration
