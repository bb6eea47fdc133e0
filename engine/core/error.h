/// @brief InputError: the exception for bad user input, naming the file, field or value at fault.
#pragma once

#include <stdexcept>
#include <string>

namespace pomeseg::core {

/// Bad input from a user or a file. what() is one line: "<subject>: <reason>", where the subject
/// names the file, field or value at fault (the command-line contract prints exactly this line).
class InputError : public std::runtime_error {
 public:
  InputError(std::string subject, std::string reason);

  [[nodiscard]] const std::string& subject() const { return subject_; }
  [[nodiscard]] const std::string& reason() const { return reason_; }

 private:
  std::string subject_;
  std::string reason_;
};

}  // namespace pomeseg::core
