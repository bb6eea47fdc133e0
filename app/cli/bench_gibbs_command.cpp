// pomeseg-cli bench gibbs: time per Gibbs sweep against part count, incremental sampler vs the naive reference.
#include "app/cli/cli_output.h"
#include "app/cli/commands.h"
#include "engine/segmentation/part_observation_set.h"
#include "engine/segmentation/part_observations.h"
#include "engine/segmentation/sampler.h"
#include "engine/segmentation/synthetic_parts.h"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

namespace pomeseg::cli {
namespace {

struct GibbsBenchOptions {
  std::vector<int> parts{250, 500, 1000, 2000, 4000};
  int warmupSweeps = 20;
  int timedSweeps = 5;
  int naiveSweeps = 1;
  int naiveMaxParts = 4000;  ///< the naive reference is skipped above this (it grows quadratically)
  std::uint64_t seed = 7;
  std::string shapes = "refit";
  bool json = false;
};

/// Least-squares slope of log(y) against log(x).
double fittedExponent(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.size() < 2) {
    return std::nan("");
  }
  double mx = 0.0;
  double my = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    mx += std::log(x[i]);
    my += std::log(y[i]);
  }
  mx /= static_cast<double>(x.size());
  my /= static_cast<double>(x.size());
  double sxy = 0.0;
  double sxx = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxy += (std::log(x[i]) - mx) * (std::log(y[i]) - my);
    sxx += (std::log(x[i]) - mx) * (std::log(x[i]) - mx);
  }
  return sxy / sxx;
}

double timeSweeps(segmentation::GibbsChain& chain, int sweeps) {
  const auto start = std::chrono::steady_clock::now();
  for (int s = 0; s < sweeps; ++s) {
    chain.sweep();
  }
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count() /
         std::max(1, sweeps);
}

int runGibbsBench(const GibbsBenchOptions& o) {
  segmentation::SamplerConfig config;
  config.shapes = o.shapes == "sampled" ? segmentation::ShapeInference::Sampled : segmentation::ShapeInference::Refit;
  std::vector<double> sizes;
  std::vector<double> incremental;
  std::vector<double> naive;
  std::vector<double> naiveSizes;
  double speedupAt1000 = std::nan("");
  if (!o.json) {
    std::printf("shapes: %s\n", o.shapes.c_str());
    std::printf("%7s %6s %6s %8s %12s %12s %12s %9s %9s\n", "parts", "apples", "comps", "apple ok", "sampler ms",
                "unculled ms", "naive ms", "culling", "algebra");
  }
  for (const int n : o.parts) {
    segmentation::SyntheticFieldOptions fieldOptions;
    fieldOptions.parts = n;
    fieldOptions.seed = o.seed;
    const auto field = segmentation::makeSyntheticField(fieldOptions);
    const segmentation::PartObservationSet observations(
        segmentation::observationsFromParts(field.parts, field.viewpoint), config.model);
    segmentation::GibbsChain chain(observations, config, o.seed);
    for (int s = 0; s < o.warmupSweeps; ++s) {
      chain.sweep();
    }
    const double samplerMs = timeSweeps(chain, o.timedSweeps);
    const auto state = chain.sample(0, o.warmupSweeps + o.timedSweeps);
    const double accuracy = segmentation::appleAccuracy(state.assignment, field.partApple);
    double unculledMs = std::nan("");
    double naiveMs = std::nan("");
    if (n <= o.naiveMaxParts && o.naiveSweeps > 0) {
      chain.setUnculled(true);  // the same state, every component scored, factors cached
      unculledMs = timeSweeps(chain, o.naiveSweeps);
      chain.setUnculled(false);
      chain.setNaiveReference(true);
      naiveMs = timeSweeps(chain, o.naiveSweeps);
      naive.push_back(naiveMs);
      naiveSizes.push_back(n);
    }
    sizes.push_back(n);
    incremental.push_back(samplerMs);
    const double speedup = naiveMs / samplerMs;
    if (n == 1000) {
      speedupAt1000 = speedup;
    }
    if (o.json) {
      nlohmann::json line{{"type", "gibbs_sweep"},
                          {"parts", n},
                          {"apples", field.apples.size()},
                          {"components", state.components},
                          {"background_parts", chain.backgroundCount()},
                          {"apple_part_accuracy", accuracy},
                          {"sampler_ms_per_sweep", samplerMs},
                          {"timed_sweeps", o.timedSweeps}};
      line["shapes"] = o.shapes;
      if (std::isfinite(naiveMs)) {
        line["unculled_ms_per_sweep"] = unculledMs;
        line["naive_ms_per_sweep"] = naiveMs;
        line["naive_sweeps"] = o.naiveSweeps;
        line["speedup"] = speedup;
        line["culling_speedup"] = unculledMs / samplerMs;
        line["algebra_speedup"] = naiveMs / unculledMs;
      }
      printJsonLine(line);
    } else {
      std::printf("%7d %6zu %6d %7.0f%% %12.2f %12.1f %12.1f %8.1fx %8.1fx\n", n, field.apples.size(), state.components,
                  100.0 * accuracy, samplerMs, unculledMs, naiveMs, unculledMs / samplerMs, naiveMs / unculledMs);
    }
  }
  const double exponent = fittedExponent(sizes, incremental);
  const double naiveExponent = fittedExponent(naiveSizes, naive);
  if (o.json) {
    nlohmann::json summary{{"type", "gibbs_summary"}, {"sampler_exponent", exponent}};
    if (std::isfinite(naiveExponent)) {
      summary["naive_exponent"] = naiveExponent;
    }
    if (std::isfinite(speedupAt1000)) {
      summary["speedup_at_1000"] = speedupAt1000;
    }
    printJsonLine(summary);
  } else {
    std::printf("fitted exponent (time ~ parts^e): sampler %.2f, naive %.2f; speedup at 1000 parts %.0fx\n", exponent,
                naiveExponent, speedupAt1000);
  }
  return 0;
}

}  // namespace

void addBenchGibbsCommand(CLI::App& bench, CommandAction& action) {
  auto o = std::make_shared<GibbsBenchOptions>();
  CLI::App* gibbs = bench.add_subcommand(
      "gibbs", "Time per Gibbs sweep vs part count: the incremental sampler and a naive reference, same run");
  gibbs->add_option("--parts", o->parts, "Part counts (synthetic field of fixed density)")
      ->capture_default_str()
      ->check(CLI::Range(10, 100000));
  gibbs->add_option("--warmup", o->warmupSweeps, "Sweeps before timing (to reach a typical state)")
      ->capture_default_str()
      ->check(CLI::Range(0, 1000));
  gibbs->add_option("--sweeps", o->timedSweeps, "Timed sweeps of the sampler")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  gibbs->add_option("--naive-sweeps", o->naiveSweeps, "Timed sweeps of the naive reference (0: skip it)")
      ->capture_default_str()
      ->check(CLI::Range(0, 100));
  gibbs->add_option("--naive-max-parts", o->naiveMaxParts, "Skip the naive reference above this many parts")
      ->capture_default_str();
  gibbs->add_option("--seed", o->seed, "Seed of the synthetic field and the chain")->capture_default_str();
  gibbs
      ->add_option("--shapes", o->shapes,
                   "refit (each fruit's sphere re-fitted per sweep) or sampled (in the posterior)")
      ->capture_default_str()
      ->check(CLI::IsMember({"refit", "sampled"}));
  gibbs->add_flag("--json", o->json, "One JSON object per result line");
  gibbs->callback([o, &action] { action = [o] { return runGibbsBench(*o); }; });
}

}  // namespace pomeseg::cli
