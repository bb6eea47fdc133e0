#include "engine/core/progress.h"

#include <gtest/gtest.h>

#include <stop_token>
#include <string>
#include <vector>

namespace pomeseg::core {
namespace {

struct Recorder : ProgressSink {
  struct Entry {
    std::string stage;
    double fraction;
    std::string message;
  };
  std::vector<Entry> entries;
  void report(std::string_view stage, double fraction, std::string_view message) override {
    entries.push_back({std::string(stage), fraction, std::string(message)});
  }
};

TEST(Progress, MapsSubStagesOntoTheOverallRange) {
  Recorder sink;
  const Progress whole(sink, "scan");
  const Progress second = whole.subStage("register", 0.5, 1.0);
  const Progress inner = second.subStage("icp", 0.5, 1.0);
  whole.report(0.25, "start");
  second.report(0.5);
  inner.report(0.5);
  ASSERT_EQ(sink.entries.size(), 3U);
  EXPECT_DOUBLE_EQ(sink.entries[0].fraction, 0.25);
  EXPECT_EQ(sink.entries[0].message, "start");
  EXPECT_EQ(sink.entries[1].stage, "register");
  EXPECT_DOUBLE_EQ(sink.entries[1].fraction, 0.75);
  EXPECT_EQ(sink.entries[2].stage, "icp");
  EXPECT_DOUBLE_EQ(sink.entries[2].fraction, 0.875);
}

TEST(Progress, ClampsOutOfRangeFractions) {
  Recorder sink;
  const Progress p(sink, "x", 0.2, 0.4);
  p.report(-3.0);
  p.report(7.0);
  EXPECT_DOUBLE_EQ(sink.entries[0].fraction, 0.2);
  EXPECT_DOUBLE_EQ(sink.entries[1].fraction, 0.4);
}

TEST(Progress, DefaultHandleIgnoresReports) {
  const Progress none;
  EXPECT_NO_THROW(none.report(0.5, "nobody listens"));
  EXPECT_NO_THROW(none.subStage("child", 0.0, 1.0).report(1.0));
}

TEST(Progress, StopRequestThrowsCancelled) {
  std::stop_source source;
  EXPECT_NO_THROW(throwIfStopRequested(source.get_token()));
  source.request_stop();
  EXPECT_THROW(throwIfStopRequested(source.get_token()), Cancelled);
}

}  // namespace
}  // namespace pomeseg::core
