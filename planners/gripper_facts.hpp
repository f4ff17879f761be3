// The gripper's facts, from their one source each: stroke, grip force and pad
// friction from bringup/params/gripper.yaml, the finger pads' shape from
// models/panda.xml. Every part that needs one takes it from here — the sim, the
// planners, grasp detection, pose reasoning, the reposers, training and the
// executive — so a gripper file with another stroke changes all of them at once.
#pragma once
#include <string>

namespace exg::planners {

struct GripperFacts {
  // bringup/params/gripper.yaml
  double stroke_m;      // full opening of the parallel jaws; each finger travels half
  double grip_force_N;  // force limit of each finger
  double pad_friction;  // sliding friction of the finger pads
  // models/panda.xml: each finger's pad, a box
  double pad_width_m;             // across the closing direction
  double pad_thickness_m;         // along the closing direction
  double pad_length_m;            // along the fingers
  double pad_centre_above_tcp_m;  // the pads' middle, measured back from the TCP along its z axis
};

inline constexpr const char* kGripperFile = EXG_SOURCE_DIR "/bringup/params/gripper.yaml";
inline constexpr const char* kRobotFile = EXG_SOURCE_DIR "/models/panda.xml";

// @throws std::runtime_error naming the file and the key when a file cannot be read,
//         a key is missing or a value is out of range.
GripperFacts load_gripper_facts(const std::string& gripper_yaml = kGripperFile, const std::string& robot_xml = kRobotFile);

// @throws std::invalid_argument naming the first fact that is not a positive number
//         (a GripperFacts{} is all zeros: a part given one refuses it).
void require_valid(const GripperFacts& gripper);

// The shipped gripper (kGripperFile, kRobotFile), loaded once: the default of every
// parameter struct that holds gripper facts.
const GripperFacts& default_gripper();

}  // namespace exg::planners
