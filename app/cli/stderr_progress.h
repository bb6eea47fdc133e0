/// @brief StderrProgress: a progress line on stderr for long pomeseg-cli commands (off with --quiet / --json).
#pragma once

#include "engine/core/progress.h"

#include <cmath>
#include <iostream>
#include <mutex>
#include <string>

namespace pomeseg::cli {

/// Threading: report() may come from worker threads; a mutex keeps lines whole.
class StderrProgress final : public core::ProgressSink {
 public:
  StderrProgress(std::string command, bool enabled) : command_(std::move(command)), enabled_(enabled) {}
  ~StderrProgress() override {
    if (enabled_ && started_) {
      std::cerr << '\n';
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
  std::mutex mutex_;
};

}  // namespace pomeseg::cli
