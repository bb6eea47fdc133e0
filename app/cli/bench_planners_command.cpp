// pomeseg-cli bench planners: the paper's Table 1 — computation time and success rate per planner.
#include "app/cli/cli_output.h"
#include "app/cli/commands.h"
#include "app/cli/scene_options.h"
#include "app/cli/stderr_progress.h"
#include "engine/core/error.h"
#include "engine/io/data_paths.h"
#include "engine/planning/planner.h"
#include "engine/planning/time_parameterization.h"
#include "engine/planning/viewpoint_planner.h"
#include "engine/sim/scene_spec.h"
#include "engine/sim/trellis_generator.h"
#include "engine/simrig/contact_check.h"
#include "engine/simrig/planning_scene_builder.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <random>

namespace pomeseg::cli {
namespace {

struct PlannerBenchOptions {
  std::string preset = "trellis-demo";
  int targets = 50;
  std::uint64_t seed = 1;
  double timeout = 2.0;
  std::vector<std::string> planners{"trajopt", "gpmp2", "chomp", "ranked", "ranked+rrt"};
  bool json = false;
  bool canopyUnknown = false;  ///< plan around the fixed obstacles only, as a scan does before it has seen the row
};

double medianOf(std::vector<double> v) {
  if (v.empty()) {
    return 0.0;
  }
  std::sort(v.begin(), v.end());
  return v.size() % 2 == 1 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

double meanOf(const std::vector<double>& v) {
  double s = 0.0;
  for (const double x : v) {
    s += x;
  }
  return v.empty() ? 0.0 : s / static_cast<double>(v.size());
}

int runPlannerBench(const PlannerBenchOptions& o) {
  StderrProgress sink("bench planners", !o.json);
  const core::Progress progress(sink, "bench planners");
  const sim::SceneSpec spec = sim::loadScene(o.preset, io::datasetsDirectory(POMESEG_SOURCE_DATASETS_DIR));
  const sim::Scene scene = sim::generateScene(spec, o.seed);
  const planning::PlanningScene planningScene = simrig::planningSceneOf(scene, {.trueCanopy = !o.canopyUnknown});
  auto body = std::make_shared<const planning::RobotBody>();
  const planning::PlanningContext context = planning::makePlanningContext(planningScene, body);

  // Targets: random reachable, collision-free camera poses on the viewing sphere, visited in
  // sequence from neutral (as a scan does).
  planning::TrellisPlane plane;
  plane.point = Eigen::Vector3d(spec.planeX - 0.08, spec.centreY, spec.bottomZ + 0.5 * spec.height);
  plane.normal = -Eigen::Vector3d::UnitX();
  plane.extentZ = {spec.bottomZ, spec.bottomZ + spec.height};
  planning::ViewSphereOptions sphere;
  sphere.candidates = std::max(60, 3 * o.targets);
  sphere.seed = o.seed;
  const robot::JointVector neutral = *robot::SawyerModel::namedPose("neutral");
  const auto candidates =
      planning::viewCandidates(plane, sphere, body->model(), body->mount(), *context.checker, neutral);
  std::vector<const planning::ViewCandidate*> reachable;
  for (const auto& c : candidates) {
    if (c.reachable) {
      reachable.push_back(&c);
    }
  }
  if (reachable.size() < 2) {
    throw core::InputError("--preset", "fewer than two reachable viewpoints on the viewing sphere of " + o.preset);
  }
  std::mt19937_64 rng(o.seed);
  std::vector<planning::PlanRequest> requests;
  robot::JointVector current = neutral;
  std::size_t previous = reachable.size();
  for (int i = 0; i < o.targets; ++i) {
    std::size_t pick = std::uniform_int_distribution<std::size_t>(0, reachable.size() - 1)(rng);
    if (pick == previous) {
      pick = (pick + 1) % reachable.size();
    }
    previous = pick;
    planning::PlanRequest r;
    r.start = current;
    r.goal = reachable[pick]->joints;
    r.timeout = o.timeout;
    requests.push_back(r);
    current = r.goal;
  }
  std::size_t straightValid = 0;
  std::vector<bool> hard;  // the straight joint-space line collides: the planner must find a way round
  for (const auto& r : requests) {
    hard.push_back(context.checker->checkSegment(r.start, r.goal).collision);
    straightValid += hard.back() ? 0 : 1;
  }
  if (o.json) {
    printJsonLine({{"type", "setup"},
                   {"preset", o.preset},
                   {"seed", o.seed},
                   {"targets", o.targets},
                   {"reachable_candidates", reachable.size()},
                   {"candidates", candidates.size()},
                   {"straight_line_valid", straightValid},
                   {"field_build_ms", context.field->buildMs()},
                   {"canopy_voxels", planningScene.canopy.size()},
                   {"canopy", o.canopyUnknown ? "unknown" : "known"},
                   {"timeout_s", o.timeout}});
  } else {
    std::printf(
        "%s seed %llu: %d targets from %zu reachable of %zu candidates; the straight joint line is already valid for "
        "%zu\n",
        o.preset.c_str(), static_cast<unsigned long long>(o.seed), o.targets, reachable.size(), candidates.size(),
        straightValid);
    std::printf("%-11s %9s %9s %9s %8s  %s\n", "planner", "mean s", "median s", "max s", "success",
                "traj. s (median)   executed paths touching: fixed obstacles, canopy");
  }
  for (std::size_t p = 0; p < o.planners.size(); ++p) {
    const auto planner = planning::makePlanner(o.planners[p], context);
    std::vector<double> times;
    std::vector<double> durations;
    std::size_t successes = 0;
    std::size_t hardSuccesses = 0;
    std::vector<double> hardTimes;
    std::map<std::string, int> winners;
    std::vector<std::string> failures;
    // Every successful path, timed as it would be executed, checked against the true scene (no padding).
    simrig::ContactCheck contacts(scene);
    for (std::size_t i = 0; i < requests.size(); ++i) {
      progress.report((static_cast<double>(p) + static_cast<double>(i) / requests.size()) / o.planners.size(),
                      o.planners[p] + " target " + std::to_string(i + 1));
      const planning::PlanResult r = planner->plan(requests[i]);
      times.push_back(r.seconds);
      if (hard[i]) {
        hardTimes.push_back(r.seconds);
        hardSuccesses += r.success ? 1 : 0;
      }
      if (r.success) {
        ++successes;
        ++winners[r.planner];
        const robot::JointTrajectory executed = planning::timeParameterize(body->model(), r.path);
        durations.push_back(executed.duration());
        contacts.check(executed);
      } else if (failures.size() < 5) {
        failures.push_back("target " + std::to_string(i + 1) + ": " + r.reason);
      }
    }
    const double rate = static_cast<double>(successes) / static_cast<double>(requests.size());
    const simrig::ContactCounts touched = contacts.counts();
    if (o.json) {
      printJsonLine(
          {{"type", "planner"},
           {"planner", o.planners[p]},
           {"targets", requests.size()},
           {"successes", successes},
           {"success_rate", rate},
           {"mean_s", meanOf(times)},
           {"median_s", medianOf(times)},
           {"max_s", *std::max_element(times.begin(), times.end())},
           {"trajectory_median_s", medianOf(durations)},
           {"hard_targets", hardTimes.size()},
           {"hard_success_rate", hardTimes.empty() ? 1.0 : static_cast<double>(hardSuccesses) / hardTimes.size()},
           {"hard_mean_s", meanOf(hardTimes)},
           {"winners", winners},
           {"failures", failures},
           {"paths_checked", touched.moves},
           {"fixed_contacts", touched.fixedContacts},
           {"canopy_contacts", touched.canopyContacts},
           {"canopy_contact_rate",
            touched.moves == 0 ? 0.0
                               : static_cast<double>(touched.canopyContacts) / static_cast<double>(touched.moves)},
           {"contacts", touched.descriptions}});
    } else {
      std::printf(
          "%-11s %9.3f %9.3f %9.3f %7.1f%%  %.2f    hard targets: %5.1f%% in %.3f s mean; touching %zu, %zu "
          "of %zu\n",
          o.planners[p].c_str(), meanOf(times), medianOf(times), *std::max_element(times.begin(), times.end()),
          100.0 * rate, medianOf(durations), hardTimes.empty() ? 100.0 : 100.0 * hardSuccesses / hardTimes.size(),
          meanOf(hardTimes), touched.fixedContacts, touched.canopyContacts, touched.moves);
      for (const auto& f : failures) {
        std::printf("            %s\n", f.c_str());
      }
    }
  }
  return 0;
}

}  // namespace

void addBenchPlannersCommand(CLI::App& bench, CommandAction& action) {
  auto o = std::make_shared<PlannerBenchOptions>();
  CLI::App* cmd = bench.add_subcommand("planners", "Table 1: computation time and success rate of each arm planner");
  cmd->add_option("--targets", o->targets, "Random camera targets on the viewing sphere, visited in sequence")
      ->capture_default_str()
      ->check(CLI::Range(1, 10000));
  cmd->add_option("--seed", o->seed, "Seed of the scene and the targets")->capture_default_str();
  addSceneOption(*cmd, cmd->add_option("--preset", o->preset, "Scene preset")->capture_default_str(), o->preset);
  cmd->add_option("--timeout", o->timeout, "Computation budget per plan (s)")
      ->capture_default_str()
      ->check(CLI::Range(0.01, 600.0));
  cmd->add_option("--planners", o->planners, "Planners to compare")
      ->capture_default_str()
      ->check(CLI::IsMember(planning::plannerNames()));
  cmd->add_flag("--canopy-unknown", o->canopyUnknown,
                "Plan around the fixed obstacles only (a scan before it has mapped the row); the executed paths' "
                "contacts with the true canopy are counted");
  cmd->add_flag("--json", o->json, "One JSON object per result line");
  cmd->callback([o, &action] { action = [o] { return runPlannerBench(*o); }; });
}

}  // namespace pomeseg::cli
