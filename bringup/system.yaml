# The whole system but the reposer, one component per process: sim, perception,
# grasping, pose reasoner, motion, executive, and the lifecycle manager that brings
# them up in order with the reposer named by $(var reposer) (and watches them, and
# restores any that is respawned). bringup/demo.yaml and bringup/learned.yaml include
# it beside their reposer's container.
#
# On two computers (README, "A cell on two computers"): cell_host:=true on the one
# with the robot (sim, executive, lifecycle manager), compute_host:=true on the one
# that sees and plans (perception, grasping, pose reasoner, motion, the reposer); one
# computer runs both (the default).
launch:
  - arg: {name: cell_host, default: "true", description: "run the robot cell's share: sim, executive, lifecycle manager"}
  - arg: {name: compute_host, default: "true", description: "run the seeing and planning share: perception, grasping, pose reasoner, motion (and the reposer)"}
  - arg: {name: reposer, description: the reposer component the lifecycle manager brings up with the rest}
  - arg: {name: respawn, default: "true", description: restart a process that dies}
  - arg: {name: respawn_window, default: "10.0", description: seconds a process must run to count as started well (five deaths in a row each sooner and it is not started again)}
  - arg: {name: heartbeat_timeout, default: "2.0", description: seconds without a heartbeat before a component is lost}
  - arg: {name: watchdog_timeout, default: "10.0", description: seconds without a heartbeat before the manager kills a stalled process so that it is respawned (0 never)}
  - arg: {name: respawn_timeout, default: "30.0", description: seconds the manager waits for a lost component to come back}
  - arg: {name: variation, default: default, description: "the sim's ranges of box size, density and friction: a file in params/variations/ (default, low_friction, large_boxes, heavy, thin, wide: all of them at once)"}
  - arg: {name: depth_sensor, default: "$(dirname)/params/depth_sensor.yaml", description: the cameras' sensor model (params/depth_perfect.yaml for perfect depth)}
  - arg: {name: service_timeout, default: "30.0", description: seconds the executive waits for any other component's answer}
  - container:
      name: sim_container
      if: $(var cell_host)
      respawn: $(var respawn)
      respawn_window: $(var respawn_window)
      components:
        - {type: sim::Sim, name: sim, params_file: "$(dirname)/params/variations/$(var variation).yaml", params: {publish_rate_hz: 0, depth_sensor_file: $(var depth_sensor)}}
  - container:
      name: perception_container
      if: $(var compute_host)
      respawn: $(var respawn)
      respawn_window: $(var respawn_window)
      components:
        - {type: perception::Perception, name: perception, params: {estimate_on_topic: false, depth_sensor_file: $(var depth_sensor)}}
  - container:
      name: grasping_container
      if: $(var compute_host)
      respawn: $(var respawn)
      respawn_window: $(var respawn_window)
      components:
        - {type: grasping::Grasping, name: grasping}
  - container:
      name: pose_reasoner_container
      if: $(var compute_host)
      respawn: $(var respawn)
      respawn_window: $(var respawn_window)
      components:
        - {type: pose_reasoner::PoseReasoner, name: pose_reasoner}
  - container:
      name: motion_container
      if: $(var compute_host)
      respawn: $(var respawn)
      respawn_window: $(var respawn_window)
      components:
        - {type: motion::Motion, name: motion}
  - container:
      name: executive_container
      if: $(var cell_host)
      respawn: $(var respawn)
      respawn_window: $(var respawn_window)
      components:
        - {type: executive::Executive, name: executive, params: {service_timeout_s: $(var service_timeout)}}
  - container:
      name: manager_container
      if: $(var cell_host)
      respawn: $(var respawn)
      respawn_window: $(var respawn_window)
      components:
        - type: lifecycle_manager::LifecycleManager
          name: lifecycle_manager
          state: active
          params:
            components: [sim, perception, grasping, pose_reasoner, motion, $(var reposer), executive]
            heartbeat_timeout_s: $(var heartbeat_timeout)
            watchdog_timeout_s: $(var watchdog_timeout)
            respawn_timeout_s: $(var respawn_timeout)
