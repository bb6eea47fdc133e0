#include "engine/core/progress.h"

#include <algorithm>
#include <utility>

namespace pomeseg::core {

Progress::Progress(ProgressSink& sink, std::string stage, double from, double to)
    : sink_(&sink), stage_(std::move(stage)), from_(from), to_(to) {}

void Progress::report(double localFraction, std::string_view message) const {
  if (sink_ == nullptr) {
    return;
  }
  const double local = std::clamp(localFraction, 0.0, 1.0);
  sink_->report(stage_, from_ + (to_ - from_) * local, message);
}

Progress Progress::subStage(std::string stage, double from, double to) const {
  Progress child = *this;
  child.stage_ = std::move(stage);
  child.from_ = from_ + (to_ - from_) * std::clamp(from, 0.0, 1.0);
  child.to_ = from_ + (to_ - from_) * std::clamp(to, 0.0, 1.0);
  return child;
}

}  // namespace pomeseg::core
