#include "engine/io/json_file.h"

#include "engine/core/error.h"
#include "engine/io/atomic_file.h"

#include <fstream>
#include <limits>
#include <sstream>

namespace pomeseg::io {

std::string readTextFile(const std::filesystem::path& path, std::uintmax_t maxBytes) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    throw core::InputError(path.string(), "no such file");
  }
  if (std::filesystem::is_directory(path, ec)) {
    throw core::InputError(path.string(), "is a folder, not a file");
  }
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (!ec && size > maxBytes) {
    throw core::InputError(path.string(),
                           "larger than " + std::to_string(maxBytes >> 20U) + " MiB: not a file this program reads");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw core::InputError(path.string(), "cannot open file");
  }
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

nlohmann::json parseJson(const std::string& text, const std::string& source) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw core::InputError(source, std::string("not valid JSON: ") + e.what());
  }
}

std::int64_t integerIn(const nlohmann::json& value, std::int64_t lo, std::int64_t hi, const std::string& source,
                       const std::string& what) {
  const std::string range = std::to_string(lo) + ".." + std::to_string(hi);
  const std::string shown = value.dump().substr(0, 40);
  if (!value.is_number_integer()) {
    throw core::InputError(source, what + " must be an integer in " + range + " (got " + shown + ")");
  }
  // nlohmann keeps a non-negative integer as unsigned: one above the int64 range is out of any range here.
  const bool huge = value.is_number_unsigned() &&
                    value.get<std::uint64_t>() > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max());
  const std::int64_t number = huge ? std::numeric_limits<std::int64_t>::max() : value.get<std::int64_t>();
  if (huge || number < lo || number > hi) {
    throw core::InputError(source, what + " is " + shown + ", outside " + range);
  }
  return number;
}

nlohmann::json readJsonFile(const std::filesystem::path& path, std::uintmax_t maxBytes) {
  return parseJson(readTextFile(path, maxBytes), path.string());
}

void writeJsonFile(const std::filesystem::path& path, const nlohmann::json& json) {
  replaceFileAtomically(path, [&](const std::filesystem::path& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    out << json.dump(2) << '\n';
    out.close();
    if (!out) {
      throw core::InputError(path.string(), "cannot write (disk full?)");
    }
  });
}

}  // namespace pomeseg::io
