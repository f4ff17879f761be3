# The gripper's facts, read by every part that needs them through planners/gripper_facts.hpp
# (sim, planners, grasp detection, pose reasoning, the reposers, training, the executive).
# The pads' shape comes from models/panda.xml.
stroke_m: 0.08      # full opening of the parallel jaws
grip_force_N: 40    # force limit of each finger
pad_friction: 1.5   # sliding friction of the finger pads
