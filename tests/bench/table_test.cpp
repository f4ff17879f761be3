// make bench's table: ratios against the baseline run in the same command, targets
// on values and on ratios, and figures that failed.
#include <gtest/gtest.h>

#include "bench/table.hpp"

namespace exg::bench {
namespace {

TEST(BenchTable, RatioAgainstTheBaseline) {
  const json r = annotate({{"value", 60.0}, {"baseline_value", 50.0}, {"ratio_max", 1.2}});
  EXPECT_DOUBLE_EQ(r["ratio"].get<double>(), 1.2);
  EXPECT_TRUE(r["met"].get<bool>()) << "a bound is inclusive";
  EXPECT_EQ(r["target"], "ratio <= 1.20");
  EXPECT_FALSE(annotate({{"value", 61.0}, {"baseline_value", 50.0}, {"ratio_max", 1.2}})["met"].get<bool>());
  EXPECT_FALSE(annotate({{"value", 0.8}, {"baseline_value", 1.0}, {"ratio_min", 0.9}})["met"].get<bool>());
}

TEST(BenchTable, BoundsOnTheValue) {
  EXPECT_TRUE(annotate({{"value", 25.0}, {"max", 30.0}})["met"].get<bool>());
  EXPECT_FALSE(annotate({{"value", 31.0}, {"max", 30.0}})["met"].get<bool>());
  EXPECT_FALSE(annotate({{"value", 31.0}, {"min", 40.0}})["met"].get<bool>());
  EXPECT_FALSE(annotate({{"value", 1.0}}).contains("met")) << "no target, no verdict";
}

TEST(BenchTable, AFailedFigureMissesItsTargetAndHasNoRatio) {
  const json r = annotate({{"value", nullptr}, {"baseline_value", 50.0}, {"ratio_max", 1.2}});
  EXPECT_FALSE(r.contains("ratio"));
  EXPECT_FALSE(r["met"].get<bool>());
  const json table = json::array({annotate({{"group", "dds"}, {"figure", "round trip"}, {"value", nullptr},
                                            {"unit", "us"}, {"note", "failed"}})});
  const std::string text = format_table(table);
  EXPECT_NE(text.find("round trip"), std::string::npos);
  EXPECT_NE(text.find("failed"), std::string::npos);
}

}  // namespace
}  // namespace exg::bench
