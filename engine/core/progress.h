/// @brief Progress reporting and cancellation for long engine work (GUI-agnostic, no Qt).
#pragma once

#include <stop_token>
#include <string>
#include <string_view>

namespace pomeseg::core {

/// Receives progress from long-running engine work.
///
/// Threading: report() is called from whatever thread runs the work (often a worker thread);
/// implementations must be thread-safe and must return quickly (queue, do not block).
class ProgressSink {
 public:
  virtual ~ProgressSink() = default;
  /// `fraction` in [0, 1] of the whole job; `stage` names the current stage; `message` is optional.
  virtual void report(std::string_view stage, double fraction, std::string_view message) = 0;
};

/// A sink that ignores everything (the default when a caller does not care).
class NullProgress final : public ProgressSink {
 public:
  void report(std::string_view /*stage*/, double /*fraction*/, std::string_view /*message*/) override {}
};

/// A light handle passed by value into engine functions: maps a local [0, 1] onto a sub-range of
/// the overall job, so nested stages report a monotone overall fraction.
///
/// Threading: as thread-safe as the sink it points to; the sink must outlive the handle.
class Progress {
 public:
  Progress() = default;
  Progress(ProgressSink& sink, std::string stage, double from = 0.0, double to = 1.0);

  /// Reports a local fraction (clamped to [0, 1]) of this stage.
  void report(double localFraction, std::string_view message = {}) const;

  /// A handle for the part [from, to] (local fractions) of this stage, under a new stage name.
  [[nodiscard]] Progress subStage(std::string stage, double from, double to) const;

 private:
  ProgressSink* sink_ = nullptr;
  std::string stage_;
  double from_ = 0.0;
  double to_ = 1.0;
};

/// Thrown by engine work that noticed a stop request; callers treat it as "cancelled", not failure.
class Cancelled : public std::exception {
 public:
  [[nodiscard]] const char* what() const noexcept override { return "cancelled"; }
};

/// Throws Cancelled when `token` has a stop request.
inline void throwIfStopRequested(const std::stop_token& token) {
  if (token.stop_requested()) {
    throw Cancelled{};
  }
}

}  // namespace pomeseg::core
