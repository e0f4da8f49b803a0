#include "coupler/RMinimumControl.hpp"

#include <gtest/gtest.h>

using namespace flexdie;

TEST(RMinimumControl, TakesTheSmallestLimitAndNamesIt) {
  RMinimumControl control({});
  const auto d = control.decide({{0.7, "r2", "sheet", "element 3"},
                                 {0.4, "r1", "sheet", "element 9"},
                                 {1.5, "r3", "sheet", ""}},
                                {}, {});
  EXPECT_DOUBLE_EQ(d.r_min, 0.4);
  EXPECT_EQ(d.controlling, "r1 (sheet: element 9)");
  EXPECT_FALSE(d.ends);
}

TEST(RMinimumControl, NeverExceedsOne) {
  RMinimumControl control({});
  EXPECT_DOUBLE_EQ(control.decide({{3.0, "r2", "die", ""}}, {}, {}).r_min, 1.0);
}

// Reference: r_out = (H - h) / dh exactly, so h lands on H to round-off.
TEST(RMinimumControl, LandsExactlyOnReportedHeightsAndTagsThem) {
  RMinimumControl control(
      {{"h", 10.0, heightTag(10.0), false}, {"h", 19.5, heightTag(19.5), true}});
  double h = 9.8;
  auto d = control.decide({{0.9, "r2", "sheet", ""}}, {{"h", h}}, {{"h", 0.5}});
  EXPECT_DOUBLE_EQ(d.r_min, (10.0 - 9.8) / 0.5);
  EXPECT_EQ(d.controlling_kind, "r_out");
  ASSERT_EQ(d.output_tags, std::vector<std::string>{"h10"});
  h += d.r_min * 0.5;
  EXPECT_NEAR(h, 10.0, 1e-14);
  // The next step is not held back by the target just reached.
  d = control.decide({{0.9, "r2", "sheet", ""}}, {{"h", h}}, {{"h", 0.5}});
  EXPECT_DOUBLE_EQ(d.r_min, 0.9);
  EXPECT_TRUE(d.output_tags.empty());
  // Approaching the end target.
  d = control.decide({}, {{"h", 19.3}}, {{"h", 1.0}});
  EXPECT_NEAR(d.r_min, 0.2, 1e-14);
  EXPECT_EQ(d.output_tags, std::vector<std::string>{"h19.5"});
  EXPECT_TRUE(d.ends);
}

TEST(RMinimumControl, AQuantityMovingAwayDoesNotLimit) {
  RMinimumControl control({{"h", 10.0, "h10", false}});
  const auto d = control.decide({}, {{"h", 5.0}}, {{"h", -0.5}});
  EXPECT_DOUBLE_EQ(d.r_min, 1.0);
}

TEST(RMinimumControl, HeightTagIsTheShortestDecimal) {
  EXPECT_EQ(heightTag(19.5), "h19.5");
  EXPECT_EQ(heightTag(30.0), "h30");
  EXPECT_EQ(heightTag(0.25), "h0.25");
}
