// HACMan's actor-critic over points, trained with TD3. Every point of an observation
// gets a feature from a PointNet-style encoder (a shared per-point MLP, a max-pooled
// global feature, and the two joined per point); the actor maps each point's feature
// to a motion in [-1, 1]^3; each of the twin critics maps (feature, motion) to that
// point's Q. An action is an object point and a motion: argmax of Q at evaluation.
// Torch stays inside td3.cpp (it is slow to compile).
#pragma once
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace exg::reposer_learned {

struct NetworkConfig {
  int features = 10;  // per point (observation.hpp's kFeatures)
  int hidden = 64;    // per-point feature width
  int global = 128;   // max-pooled feature width
  // Lengths (the positions and goal flows, observation.hpp) enter the network in this
  // unit: in metres a box's points differ by centimetres, which the first layer can
  // barely tell apart next to unit normals and masks. Checkpoints from before it: 1.
  double length_unit_m = 0.1;
};

struct Td3Params {
  double gamma = 0.99;
  double tau = 0.005;            // target networks follow by this share per update
  double actor_lr = 3e-4;
  double critic_lr = 3e-4;
  double policy_noise = 0.2;     // target policy smoothing ...
  double noise_clip = 0.5;       // ... clipped to this
  int policy_delay = 2;          // critic updates per actor and target update
  int actor_start = 0;           // critic updates before the actor's first: a raw critic's
                                 // slopes drive a tanh actor into its corners, where it sticks
  double bc_weight = 0;          // pull of the actor towards demonstrated motions (TD3+BC); 0: none
  double actor_q_weight = 1;     // of the critic's Q in the actor's loss; 0 with bc_weight: BC alone
  // DQfD's large-margin term on the critics, for demonstrated transitions: every other
  // object point (with the actor's motion there) should score at least `margin` below
  // the demonstrated point and motion, the margin growing from 0 at the demonstrated
  // point to `margin` at `margin_radius_m` from it (neighbours are as good a contact).
  // It is what teaches the point choice, which the BC term on motions does not. 0: none.
  double margin_weight = 0;
  double margin = 0.1;
  double margin_radius_m = 0.03;
};

// A batch of transitions, as plain numbers; every observation has `points` points,
// the first `object_points` of them the object's, the first three features of each
// its position (observation.hpp's kPositionFeature; the margin term measures with them).
struct Batch {
  int size = 0, points = 0, object_points = 0, features = 10;
  std::vector<float> obs, next_obs;  // size × points × features
  std::vector<int64_t> point;        // the object point acted at
  std::vector<float> action;         // size × 3, in [-1, 1]
  std::vector<float> reward, done;   // size
  std::vector<float> demo;           // size: 1 where the action is a demonstration
};

struct UpdateStats {
  double critic_loss = 0;
  double actor_loss = 0;  // of the last actor update
  double q_mean = 0;      // of the critics at the batch's actions
  bool actor_updated = false;
};

// What the actor and the first critic say about one observation's object points.
struct PointScores {
  std::vector<float> q;                      // per object point
  std::vector<std::array<float, 3>> motion;  // the actor's, in [-1, 1]
};

class Td3 {
 public:
  Td3(const NetworkConfig& network, const Td3Params& params, uint64_t seed);
  ~Td3();
  Td3(const Td3&) = delete;
  Td3& operator=(const Td3&) = delete;

  // `features`: points × network.features, the first `object_points` the object's.
  PointScores evaluate(const std::vector<float>& features, int object_points) const;
  // Q of both critics at the batch's own actions (for tests and diagnostics).
  std::array<std::vector<float>, 2> q_values(const Batch& batch) const;
  UpdateStats update(const Batch& batch);
  int64_t updates() const;

  // The networks, targets, optimisers and configuration in one file; loading restores
  // them exactly, so training can resume. @throws std::runtime_error on a bad file or a
  // checkpoint of another network shape.
  // `metadata` (any text, e.g. the observation's and the action's settings as JSON) is
  // kept with it.
  void save(const std::string& path, const std::string& metadata = "") const;
  static std::unique_ptr<Td3> load(const std::string& path, const Td3Params* params = nullptr);
  const NetworkConfig& network() const;
  // What the last save or load kept with the networks.
  const std::string& metadata() const;

  // Torch's intra-op threads for this process.
  static void set_threads(int threads);
  // Torch's random generator (the target policy's smoothing noise).
  static void seed(uint64_t seed);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace exg::reposer_learned
