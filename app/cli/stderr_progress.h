/// @brief StderrProgress: a progress line on stderr for long pomeseg-cli commands (off with --quiet / --json).
#pragma once

#include "engine/core/progress.h"

#include <cmath>
#include <exception>
#include <iostream>
#include <mutex>
#include <string>

namespace pomeseg::cli {

/// Threading: report() may come from worker threads; a mutex keeps lines whole.
class StderrProgress final : public core::ProgressSink {
 public:
  StderrProgress(std::string command, bool enabled)
      : command_(std::move(command)), enabled_(enabled), exceptionsAtStart_(std::uncaught_exceptions()) {}
  /// Ends the progress line; when an error is on its way out (an exception unwinding), the line is erased instead, so
  /// the error stays the only line on stderr.
  ~StderrProgress() override {
    if (enabled_ && started_) {
      if (std::uncaught_exceptions() > exceptionsAtStart_) {
        std::cerr << '\r' << std::string(80, ' ') << '\r' << std::flush;
      } else {
        std::cerr << '\n';
      }
    }
  }
  StderrProgress(const StderrProgress&) = delete;
  StderrProgress& operator=(const StderrProgress&) = delete;

  void report(std::string_view /*stage*/, double fraction, std::string_view message) override {
    write(fraction, message);
  }
  void write(double fraction, std::string_view message) {
    if (!enabled_) {
      return;
    }
    const std::lock_guard lock(mutex_);
    started_ = true;
    std::string text(message.substr(0, 48));
    text.resize(48, ' ');
    std::cerr << "\rpomeseg-cli: " << command_ << ' ' << static_cast<int>(std::lround(fraction * 100)) << "% " << text
              << std::flush;
  }

 private:
  std::string command_;
  bool enabled_;
  bool started_ = false;
  int exceptionsAtStart_ = 0;
  std::mutex mutex_;
};

}  // namespace pomeseg::cli
