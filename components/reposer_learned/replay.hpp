// The trainer's replay: transitions as plain numbers, the demonstrations among them
// kept for good (DQfD) and the rest in a ring of the last `capacity`; batches draw a
// fixed share from the demonstrations or, by default, uniformly from all. A file of
// transitions lets the slow part of a run — reposer_mpc's demonstrations — be made
// once and learned from by many runs. No torch.
#pragma once
#include <array>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "components/reposer_learned/observation.hpp"
#include "components/reposer_learned/td3.hpp"

namespace exg::reposer_learned {

struct Transition {
  std::vector<float> obs, next;  // points × features each
  int64_t point = 0;
  std::array<float, 3> action{};
  float reward = 0, done = 0, demo = 0;
};

class Replay {
 public:
  // `demo_share`: the share of each batch drawn from the demonstrations (while there
  // are both kinds); 0 or less: every transition equally likely.
  explicit Replay(int64_t capacity, double demo_share = 0);
  void push(Transition t);
  std::size_t size() const { return demos_.size() + ring_.size(); }
  std::size_t demonstrations() const { return demos_.size(); }
  Batch sample(int size, int points, int object_points, std::mt19937_64& rng) const;
  // Every transition kept, demonstrations first.
  std::vector<const Transition*> all() const;

 private:
  const Transition& draw(std::mt19937_64& rng) const;
  std::size_t capacity_, next_ = 0;
  double demo_share_;
  std::vector<Transition> demos_, ring_;
};

// What a file of transitions says about how they were made.
struct TransitionFileHeader {
  int points = 0, object_points = 0, features = kFeatures;
  int64_t transitions = 0;
  int64_t demonstrated_steps = 0;  // environment steps they stand for
  uint64_t next_episode_seed = 0;  // the first benchmark seed they did not use
  double seconds = 0;              // of making them
  std::string settings;            // the observation's and action's settings (JSON)
};

// @throws std::runtime_error when the file cannot be written.
void save_transitions(const std::string& path, const TransitionFileHeader& header,
                      const std::vector<const Transition*>& transitions);
// Reads a file save_transitions wrote; `header` gets its header.
// @throws std::runtime_error on a file that is not one, or is cut short.
std::vector<Transition> load_transitions(const std::string& path, TransitionFileHeader& header);

}  // namespace exg::reposer_learned
