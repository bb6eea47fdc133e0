/// @brief VtkMessageLog: routes VTK's error and warning output to a callback and counts it.
#pragma once

#include <functional>
#include <string>

namespace pomeseg::widgets {

/// While an instance lives, VTK's global output window is replaced: errors and warnings go to
/// `sink` (if any) and are counted; VTK never opens its own console or message box.
///
/// Threading: create and destroy on the GUI thread; VTK may report from any thread, so `sink`
/// must be thread-safe. Only one instance may exist at a time.
class VtkMessageLog {
 public:
  enum class Level { Error, Warning, Text };
  using Sink = std::function<void(Level level, const std::string& message)>;

  explicit VtkMessageLog(Sink sink = {});
  ~VtkMessageLog();
  VtkMessageLog(const VtkMessageLog&) = delete;
  VtkMessageLog& operator=(const VtkMessageLog&) = delete;

  [[nodiscard]] int errors() const;
  [[nodiscard]] int warnings() const;
  [[nodiscard]] std::string lastError() const;
};

}  // namespace pomeseg::widgets
