// The evaluator's rules and exg eval's results files, as a plain library (no DDS, no
// simulator): how success is judged from the ground truth, how certification
// outcomes are counted, and how results files are read, checked, merged and summed
// up. `exg eval` and `exg report` both go through it, so they count alike.
//
// Success, judged by the evaluator from the ground truth: the episode is certified
// ungraspable at the start, the executive ended it holding the box, and through at
// least `min_hold_s` of sim time that ends with the episode the box's lowest corner is
// at least `min_height_m` above the bin floor with both finger pads on it, in every
// ground-truth sample (the sim publishes one each 20 ms of sim time while a command
// runs; a lost sample makes the episode a failure, not a guess).
//
// Certification has three outcomes: ungraspable (the benchmark's episodes), graspable
// at the start (excluded, as the benchmark defines), and could not tell (the system
// failed before it could say: a failure, in the denominator).
#pragma once
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "exg/msg/types.hpp"

namespace exg::results {

using json = nlohmann::json;

struct SuccessRule {
  double min_height_m = 0.05;  // the box's lowest corner above the bin floor
  double min_hold_s = 1.0;     // of sim time, to the end of the episode
};

// Height of the box's lowest corner above the floor in one ground-truth sample.
double lowest_corner_height(const msg::GroundTruth& truth);

struct HoldVerdict {
  bool held = false;
  double held_s = 0;            // the last unbroken stretch lifted and between the pads
  double max_height_m = 0;      // the lowest corner's greatest height above the floor
  std::string why_not;          // empty when held
};

// Judges `samples` (one episode's ground truth, in the order published) by `rule`.
HoldVerdict judge_hold(const std::vector<msg::GroundTruth>& samples, const SuccessRule& rule = {});

// "ungraspable", "graspable" or "could_not_tell".
std::string to_string(msg::Certification c);
// A result line's certification; lines from before the three outcomes (a `certified`
// flag) read as ungraspable, graspable (not_certified) or could not tell.
std::string certification_of(const json& line);

// The parts of a line that depend on the machine, not on the seed and the code: stage
// and decision times, the job that ran it, and the interruptions of lost components
// (the retry's result stands). A seed's line without them is the same on any load and
// with any number of jobs.
json without_timing(json line);

struct ResultsFile {
  std::vector<json> lines;       // one per episode, in file order
  std::vector<json> provenance;  // what ran: one record per exg eval run that wrote to it
  bool torn_last_line = false;   // a run killed mid-write left a partial last line (skipped)
};

// Reads a results file. @throws std::runtime_error naming the file and line for a line
// that is not JSON (only a torn last line is let through) or lacks a field a summary
// needs.
ResultsFile read_results(const std::string& path);

// One share of a benchmark's seeds, `exg eval --shard K/N` (K from 1): every N-th
// seed from the K-th, so the N shards are disjoint, make the whole together, differ
// in size by one at most, and each has the same mix of boxes (a seed's box is drawn
// independently of its neighbours').
struct Shard {
  int index = 1, count = 1;
};
// "K/N" with 1 <= K <= N. @throws std::invalid_argument saying what is wrong.
Shard parse_shard(const std::string& text);
std::vector<uint64_t> shard_of(const std::vector<uint64_t>& seeds, Shard shard);

// The lines of several files (shards) as one, a seed once. @throws std::runtime_error
// when one seed has two different results (timing aside), naming both files.
ResultsFile merge_results(const std::vector<std::string>& paths);

struct Tally {
  int successes = 0, trials = 0;
};

struct Summary {
  int episodes = 0;
  int ungraspable = 0, graspable = 0, could_not_tell = 0;
  int successes = 0;
  int disagreements = 0;                     // the executive's grasp judgement against the evaluator's
  std::map<std::string, int> outcomes;       // over the benchmark's episodes (the denominator)
  std::map<std::string, Tally> by_size, by_friction, by_density;
  std::vector<double> decision_s;            // every re-posing decision's time
  int denominator() const { return ungraspable + could_not_tell; }
};

// The outcome of one line: "success", its failure reason, "not_held" (the executive
// took it for a grasp, the evaluator did not), "could_not_tell: <reason>", or
// "graspable at the start (excluded)".
std::string outcome_of(const json& line);

Summary summarize(const std::vector<json>& lines);

// The text exg eval prints: counts by certification, success with its 95% Wilson
// interval, outcomes, success by size and friction, decision times.
std::string format_summary(const Summary& s);

}  // namespace exg::results
