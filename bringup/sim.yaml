# The simulated world, perception, grasp detection, pose reasoning and motion planning:
#   exg launch bringup/sim.yaml [publish_rate_hz:=2]
#   exg topic hz exg/sim/points       exg topic echo exg/sim/robot_state
launch:
  - arg: {name: publish_rate_hz, default: "1", description: clouds per second on exg/sim/points}
  - arg: {name: real_time, default: "false", description: pace the physics to the wall clock}
  - container:
      name: sim_container
      respawn: true
      components:
        - type: sim::Sim
          name: sim
          state: active
          params:
            publish_rate_hz: $(var publish_rate_hz)
            real_time: $(var real_time)
  - container:
      name: motion_container
      respawn: true
      components:
        - type: motion::Motion
          name: motion
          state: active
  - container:
      name: perception_container
      respawn: true
      # clouds at publish_rate_hz: freed large blocks are reused rather than unmapped,
      # a tenth of the CPU per cloud received (runtime/container/main.cpp)
      env: {EXG_MALLOC_MMAP_THRESHOLD: adaptive}
      components:
        - type: perception::Perception
          name: perception
          state: active
          remaps: {points: exg/sim/points}
  - container:
      name: grasping_container
      respawn: true
      components:
        - type: grasping::Grasping
          name: grasping
          state: active
  - container:
      name: pose_reasoner_container
      respawn: true
      components:
        - type: pose_reasoner::PoseReasoner
          name: pose_reasoner
          state: active
