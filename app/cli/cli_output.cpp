#include "app/cli/cli_output.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <iostream>
#include <string>

namespace pomeseg::cli {
namespace {
std::string flatten(std::string_view text) {
  std::string line(text);
  std::replace_if(
      line.begin(), line.end(), [](char c) { return c == '\n' || c == '\r'; }, ' ');
  while (!line.empty() && line.back() == ' ') {
    line.pop_back();
  }
  return line;
}
}  // namespace

void printError(std::string_view message) {
  std::cerr << "pomeseg-cli: " << flatten(message) << '\n';
}

void printWarning(std::string_view message) {
  std::cerr << "pomeseg-cli: warning: " << flatten(message) << '\n';
}

void printJsonLine(const nlohmann::json& object) {
  std::cout << object.dump() << '\n' << std::flush;
}

}  // namespace pomeseg::cli
