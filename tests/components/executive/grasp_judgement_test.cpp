// The executive's own grasp judgement, from the finger width alone.
#include "components/executive/grasp_judgement.hpp"

#include <gtest/gtest.h>

namespace {

using exg::executive::judge_grasp;

TEST(GraspJudgement, FingersSteadyOnSomethingHold) {
  // Closed at 41 mm, 40.6-41.2 mm through the lift, 40.5-40.9 through the hold.
  EXPECT_EQ(judge_grasp({{0.041, 0.041}, {0.0406, 0.0412}, {0.0405, 0.0409}}), "");
}

TEST(GraspJudgement, FingersClosedOnNothingOrClosingDuringTheHoldDoNot) {
  EXPECT_EQ(judge_grasp({{0.001, 0.001}, {0.001, 0.001}}), "the fingers closed on nothing (1.0 mm apart)");
  EXPECT_EQ(judge_grasp({{0.041, 0.041}, {0.04, 0.041}, {0.0, 0.04}}),
            "the fingers closed to 0.0 mm during lift and hold: the object slipped out");
  EXPECT_EQ(judge_grasp({{0.041, 0.041}, {0.033, 0.041}}),
            "the finger width changed by 8.0 mm during lift and hold: the object moved in the grasp");
  EXPECT_EQ(judge_grasp({}), "no finger width was measured after the close");
}

}  // namespace
