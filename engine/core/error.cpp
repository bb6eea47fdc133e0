#include "engine/core/error.h"

#include <algorithm>
#include <utility>

namespace pomeseg::core {
namespace {
std::string oneLine(std::string text) {
  std::replace_if(
      text.begin(), text.end(), [](char c) { return c == '\n' || c == '\r'; }, ' ');
  return text;
}
}  // namespace

InputError::InputError(std::string subject, std::string reason)
    : std::runtime_error(oneLine(subject.empty() ? reason : subject + ": " + reason)),
      subject_(std::move(subject)),
      reason_(std::move(reason)) {}

}  // namespace pomeseg::core
