// A scan's final segmentation continues its streamed posterior: the settings of a continued run, and which runs
// continue.
#include "engine/scan/scan_segmentation.h"

#include "engine/scan/active_scan.h"

#include <gtest/gtest.h>

namespace pomeseg::scan {
namespace {

TEST(ContinuedConfig, KeepsAsManySamplesWithAThirdOfTheBurnIn) {
  segmentation::SegmentationConfig config;
  config.sampler.sweeps = 120;
  config.sampler.burnIn = 40;
  config.sampler.refitStartSweeps = 20;
  const segmentation::SegmentationConfig continued = continuedConfig(config);
  EXPECT_EQ(continued.sampler.burnIn, 13);
  EXPECT_EQ(continued.sampler.sweeps - continued.sampler.burnIn, 80);
  EXPECT_EQ(continued.sampler.refitStartSweeps, 0);
  EXPECT_EQ(continued.sampler.chains, config.sampler.chains);
  config.sampler.sweeps = 2;
  config.sampler.burnIn = 2;
  const segmentation::SegmentationConfig tiny = continuedConfig(config);
  EXPECT_EQ(tiny.sampler.burnIn, 1);
  EXPECT_EQ(tiny.sampler.sweeps, 1);
}

TEST(InterimConfig, FollowsTheRunsModelWithOneShortChain) {
  segmentation::SegmentationConfig config;
  config.method = "baseline";
  config.sampler.model.noiseSigma = 0.005;
  config.sampler.shapes = segmentation::ShapeInference::Sampled;
  const segmentation::SegmentationConfig interim = interimConfig(config);
  EXPECT_EQ(interim.method, "dp-gpis");
  EXPECT_DOUBLE_EQ(interim.sampler.model.noiseSigma, 0.005);
  EXPECT_EQ(interim.sampler.shapes, segmentation::ShapeInference::Sampled);
  EXPECT_EQ(interim.sampler.chains, 1);
  EXPECT_EQ(interim.sampler.sweeps, 40);
  EXPECT_FALSE(interim.surfaces);
}

TEST(SegmentScan, WithoutAPreviousPosteriorStartsAfresh) {
  const perception::PipelineResult empty;
  const segmentation::SegmentationResult r = segmentScan(empty, segmentation::SegmentationConfig{}, std::nullopt);
  EXPECT_FALSE(r.continued);
  segmentation::SegmentationResult baseline;
  baseline.method = "baseline";
  const segmentation::SegmentationResult b = segmentScan(empty, segmentation::SegmentationConfig{}, baseline);
  EXPECT_FALSE(b.continued) << "a previous result of another method (no chains) is not continued";
}

}  // namespace
}  // namespace pomeseg::scan
