#include "engine/planning/ranked_planner.h"

#include "engine/planning/chomp_planner.h"
#include "engine/planning/gpmp2_planner.h"
#include "engine/planning/rrt_connect_planner.h"
#include "engine/planning/trajopt_planner.h"

#include <chrono>
#include <mutex>
#include <optional>
#include <thread>

namespace pomeseg::planning {

RankedPlanner::RankedPlanner(const PlanningContext& context, bool withRrt, double rrtMinimumTimeout)
    : withRrt_(withRrt), rrtMinimumTimeout_(rrtMinimumTimeout) {
  optimisers_.push_back(std::make_unique<TrajOptPlanner>(context));
  optimisers_.push_back(std::make_unique<Gpmp2Planner>(context));
  optimisers_.push_back(std::make_unique<ChompPlanner>(context));
  if (withRrt_) {
    rrt_ = std::make_unique<RrtConnectPlanner>(context);
  }
}

PlanResult RankedPlanner::plan(const PlanRequest& request, const std::stop_token& stop) {
  const auto started = std::chrono::steady_clock::now();
  std::mutex mutex;
  std::optional<PlanResult> winner;
  std::vector<PlannerAttempt> attempts(optimisers_.size());
  std::stop_source losers;
  // An outside stop request reaches every optimiser.
  const std::stop_callback forward(stop, [&losers] { losers.request_stop(); });
  {
    std::vector<std::jthread> threads;
    threads.reserve(optimisers_.size());
    for (std::size_t i = 0; i < optimisers_.size(); ++i) {
      threads.emplace_back([&, i] {
        PlanResult r = optimisers_[i]->plan(request, losers.get_token());
        const std::lock_guard lock(mutex);
        attempts[i] = {r.planner, r.success, r.cancelled, r.seconds, r.reason};
        if (r.success && !winner) {
          winner = std::move(r);
          losers.request_stop();
        }
      });
    }
    // Threads join here; the winner's stop request makes the others return promptly.
  }
  PlanResult result;
  if (winner) {
    result = std::move(*winner);
  } else {
    result.planner = name();
    result.reason = "every optimiser failed:";
    for (const auto& a : attempts) {
      result.reason += " " + a.planner + " (" + a.reason + ")";
    }
    result.cancelled = stop.stop_requested();
  }
  result.attempts = attempts;
  const double spent = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  if (!result.success && rrt_ && !stop.stop_requested()) {
    PlanRequest fallback = request;
    fallback.timeout = std::max(rrtMinimumTimeout_, request.timeout - spent);
    PlanResult r = rrt_->plan(fallback, stop);
    result.attempts.push_back({r.planner, r.success, r.cancelled, r.seconds, r.reason});
    if (r.success) {
      r.attempts = std::move(result.attempts);
      result = std::move(r);
    } else {
      result.reason += "; rrtconnect (" + r.reason + ")";
    }
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return result;
}

}  // namespace pomeseg::planning
