// The evaluator's rules and results files (tools/exg/results.hpp), without a system:
// ground-truth samples and result lines made by hand.
#include "tools/exg/results.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "tools/exg/stats.hpp"

namespace {

using namespace exg;
using results::json;

constexpr double kFloor = 0.01;

// A 0.20 x 0.12 x 0.04 m box at height `lowest` (its lowest corner above the floor), flat
// or stood on its end, at sim time t.
msg::GroundTruth sample(double t, double lowest, bool between_pads, bool on_end = false) {
  msg::GroundTruth g;
  g.seed = 7;
  g.header.stamp.sec = static_cast<int32_t>(std::floor(t));
  g.header.stamp.nanosec = static_cast<uint32_t>(std::lround((t - std::floor(t)) * 1e9));
  g.box_size = {0.20, 0.12, 0.04};
  g.floor_z = kFloor;
  g.box_between_pads = between_pads;
  if (on_end) {  // the 0.20 m edge vertical: a quarter turn about y
    g.box_pose.orientation = {0, std::sqrt(0.5), 0, std::sqrt(0.5)};
    g.box_pose.position.z = kFloor + lowest + 0.10;
  } else {
    g.box_pose.orientation = {0, 0, 0, 1};
    g.box_pose.position.z = kFloor + lowest + 0.02;
  }
  return g;
}

// Samples every 20 ms from t0 to t1 (inclusive) at `lowest`.
void add(std::vector<msg::GroundTruth>& v, double t0, double t1, double lowest, bool between, bool on_end = false) {
  for (double t = t0; t <= t1 + 1e-9; t += 0.02) v.push_back(sample(t, lowest, between, on_end));
}

TEST(Evaluator, TheLowestCornerIsMeasuredFromTheFloorInAnyPose) {
  EXPECT_NEAR(results::lowest_corner_height(sample(0, 0, false)), 0, 1e-9);
  EXPECT_NEAR(results::lowest_corner_height(sample(0, 0.07, false, true)), 0.07, 1e-9);
  // A box stood on its end has its centre 0.10 m up, and is not lifted at all.
  msg::GroundTruth standing = sample(0, 0, false, true);
  EXPECT_NEAR(standing.box_pose.position.z - kFloor, 0.10, 1e-9);
  EXPECT_NEAR(results::lowest_corner_height(standing), 0, 1e-9);
}

TEST(Evaluator, AScriptedLiftAndHoldIsASuccess) {
  std::vector<msg::GroundTruth> v;
  add(v, 0, 3, 0, false);          // re-posing, on the floor
  add(v, 3.02, 3.5, 0.02, true);   // lifting
  add(v, 3.52, 4.8, 0.08, true);   // lifted and held 1.28 s
  const auto h = results::judge_hold(v);
  EXPECT_TRUE(h.held) << h.why_not;
  EXPECT_NEAR(h.held_s, 1.28, 1e-6);
  EXPECT_NEAR(h.max_height_m, 0.08, 1e-9);
}

TEST(Evaluator, ABoxThatSlipsDuringTheHoldIsNoSuccess) {
  std::vector<msg::GroundTruth> v;
  add(v, 0, 0.5, 0.08, true);      // lifted for half a second...
  add(v, 0.52, 1.5, 0.0, false);   // ...then it slipped out and lies on the floor
  const auto h = results::judge_hold(v);
  EXPECT_FALSE(h.held);
  EXPECT_EQ(h.why_not, "at the end the box's lowest corner was 0 mm above the floor, not between the pads");

  std::vector<msg::GroundTruth> brief;  // held at the end, but not for long enough
  add(brief, 0, 0.6, 0.08, true);
  EXPECT_FALSE(results::judge_hold(brief).held);
  EXPECT_EQ(results::judge_hold(brief).why_not, "held 0.60 s of the 1.00 s needed");

  std::vector<msg::GroundTruth> sagging;  // between the pads all along, below 5 cm for a moment
  add(sagging, 0, 0.5, 0.08, true);
  add(sagging, 0.52, 0.6, 0.04, true);
  add(sagging, 0.62, 1.5, 0.08, true);
  EXPECT_FALSE(results::judge_hold(sagging).held);

  std::vector<msg::GroundTruth> standing;  // stood on its end: centre high, nothing lifted
  add(standing, 0, 2, 0.0, true, true);
  EXPECT_FALSE(results::judge_hold(standing).held);
  EXPECT_EQ(results::judge_hold(standing).why_not,
            "the box's lowest corner never rose 50 mm above the floor (at most 0 mm)");
  EXPECT_EQ(results::judge_hold({}).why_not, "no ground truth was seen");
}

json line(uint64_t seed, const std::string& certification, bool success, const std::string& reason = "") {
  return {{"seed", seed},           {"reposer", "mpc"},   {"certification", certification}, {"success", success},
          {"failure_reason", reason}, {"actions", json::array()}, {"goal_flow", json::array()},
          {"stage_seconds", {{"reset", 0.1}}}, {"box_size", {0.2, 0.12, 0.04}}, {"friction", 0.5},
          {"box_mass", 0.1},        {"executive_grasped", success}};
}

TEST(Evaluator, AFailureBeforeCertificationIsInTheDenominator) {
  const auto s = results::summarize({line(0, "ungraspable", true), line(1, "ungraspable", false, "dropped"),
                                     line(2, "could_not_tell", false, "perception_failed"),
                                     line(3, "graspable", false, "not_certified")});
  EXPECT_EQ(s.episodes, 4);
  EXPECT_EQ(s.ungraspable, 2);
  EXPECT_EQ(s.could_not_tell, 1);
  EXPECT_EQ(s.graspable, 1);
  EXPECT_EQ(s.denominator(), 3);
  EXPECT_EQ(s.successes, 1);
  EXPECT_EQ(s.outcomes.at("could_not_tell: perception_failed"), 1);
  EXPECT_EQ(s.outcomes.count("graspable at the start (excluded)"), 0u);
  const std::string text = results::format_summary(s);
  EXPECT_NE(text.find("grasp success: 1/3 = 33.3%"), std::string::npos) << text;
  EXPECT_NE(text.find("1 could not tell (failures, counted)"), std::string::npos) << text;
}

TEST(Evaluator, LinesFromBeforeTheThreeOutcomesReadAsTheyMeant) {
  json old = line(0, "", false, "capture_failed");
  old.erase("certification");
  old["certified"] = false;
  EXPECT_EQ(results::certification_of(old), "could_not_tell");
  old["failure_reason"] = "not_certified";
  EXPECT_EQ(results::certification_of(old), "graspable");
  old["certified"] = true;
  EXPECT_EQ(results::certification_of(old), "ungraspable");
}

TEST(Evaluator, WilsonIntervalsMatchKnownValues) {
  // 175/200 and 129/200: the published figures; 0/10 and 10/10 at the edges.
  auto [lo, hi] = cli::wilson_interval(175, 200);
  EXPECT_NEAR(lo, 0.822, 5e-4);
  EXPECT_NEAR(hi, 0.914, 5e-4);
  std::tie(lo, hi) = cli::wilson_interval(129, 200);
  EXPECT_NEAR(lo, 0.577, 5e-4);
  EXPECT_NEAR(hi, 0.708, 5e-4);
  std::tie(lo, hi) = cli::wilson_interval(0, 10);
  EXPECT_NEAR(lo, 0.0, 1e-9);
  EXPECT_NEAR(hi, 0.2775, 5e-4);
  std::tie(lo, hi) = cli::wilson_interval(10, 10);
  EXPECT_NEAR(lo, 0.7225, 5e-4);
  EXPECT_NEAR(hi, 1.0, 1e-9);
}

class ResultsFiles : public ::testing::Test {
 protected:
  std::filesystem::path dir_ = std::filesystem::temp_directory_path() /
                               ("results_test_" + std::to_string(::getpid()));
  void SetUp() override { std::filesystem::create_directories(dir_); }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) {
    const auto p = (dir_ / name).string();
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }
};

TEST_F(ResultsFiles, ATornLastLineIsSkippedAndAnyOtherBadLineNamed) {
  const std::string good = line(0, "ungraspable", true).dump() + "\n" + line(1, "ungraspable", false, "dropped").dump() + "\n";
  const auto torn = write("torn.jsonl", good + R"({"seed": 2, "repos)");
  const auto f = results::read_results(torn);
  EXPECT_TRUE(f.torn_last_line);
  ASSERT_EQ(f.lines.size(), 2u);

  const auto bad = write("bad.jsonl", line(0, "ungraspable", true).dump() + "\n{not json\n" +
                                          line(1, "ungraspable", true).dump() + "\n");
  try {
    results::read_results(bad);
    FAIL() << "a malformed line that is not the last must be an error";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), bad + ":2: not a JSON object ({not json)");
  }
  json no_actions = line(3, "ungraspable", true);
  no_actions.erase("actions");
  const auto missing = write("missing.jsonl", good + no_actions.dump() + "\n");
  try {
    results::read_results(missing);
    FAIL() << "a line missing a field must be an error";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), missing + ":3: the result has no 'actions'");
  }
}

TEST_F(ResultsFiles, ShardsMergeASeedOnceAndRefuseTwoResultsForOne) {
  json a0 = line(0, "ungraspable", true), a1 = line(1, "ungraspable", false, "dropped");
  json b1 = a1, b2 = line(2, "could_not_tell", false, "reset_failed");
  b1["stage_seconds"]["reset"] = 0.7;  // timing differs between runs: the same result
  const auto a = write("a.jsonl", json{{"provenance", {{"commit", "abc"}}}}.dump() + "\n" + a0.dump() + "\n" + a1.dump() + "\n");
  const auto b = write("b.jsonl", b1.dump() + "\n" + b2.dump() + "\n");
  const auto merged = results::merge_results({a, b});
  ASSERT_EQ(merged.lines.size(), 3u);
  ASSERT_EQ(merged.provenance.size(), 1u);
  EXPECT_EQ(merged.provenance[0]["commit"], "abc");

  json c1 = line(1, "ungraspable", true);
  const auto c = write("c.jsonl", c1.dump() + "\n");
  try {
    results::merge_results({a, c});
    FAIL() << "one seed with two different results must be refused";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "seed 1 has two different results: " + a + ":3 (dropped) and " + c + ":1 (success)");
  }
}

// exg eval --shard K/N: disjoint shares that make the whole, alike in size.
TEST(Shards, EveryNthSeedFromTheKthDisjointAndWhole) {
  std::vector<uint64_t> seeds;
  for (uint64_t s = 100; s < 107; ++s) seeds.push_back(s);
  EXPECT_EQ(results::shard_of(seeds, results::parse_shard("1/3")), (std::vector<uint64_t>{100, 103, 106}));
  EXPECT_EQ(results::shard_of(seeds, results::parse_shard("2/3")), (std::vector<uint64_t>{101, 104}));
  EXPECT_EQ(results::shard_of(seeds, results::parse_shard("3/3")), (std::vector<uint64_t>{102, 105}));
  EXPECT_EQ(results::shard_of(seeds, results::parse_shard("1/1")), seeds);
  EXPECT_TRUE(results::shard_of({5}, results::parse_shard("2/2")).empty());
  for (const char* bad : {"0/2", "3/2", "2", "1/", "/2", "a/b", "1/2/3", "-1/2", ""})
    EXPECT_THROW(results::parse_shard(bad), std::invalid_argument) << bad;
}

}  // namespace
