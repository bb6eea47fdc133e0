#include "engine/io/json_file.h"

#include "engine/core/error.h"
#include "engine/io/atomic_file.h"

#include <fstream>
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
