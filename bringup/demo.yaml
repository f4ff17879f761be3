# The whole system, one component per process, with reposer_mpc re-posing; brought up
# in order by the lifecycle manager (bringup/system.yaml holds all but the reposer).
#   exg launch bringup/demo.yaml        then, e.g.:  exg lifecycle list
# `make demo` runs seeded episodes on it with exg eval and writes the report.
launch:
  - arg: {name: cell_host, default: "true", description: "run the robot cell's share: sim, executive, lifecycle manager"}
  - arg: {name: compute_host, default: "true", description: "run the seeing and planning share: perception, grasping, pose reasoner, motion, the reposer"}
  - arg: {name: respawn, default: "true", description: restart a process that dies}
  - arg: {name: respawn_window, default: "10.0", description: seconds a process must run to count as started well (five deaths in a row each sooner and it is not started again)}
  - arg: {name: heartbeat_timeout, default: "2.0", description: seconds without a heartbeat before a component is lost}
  - arg: {name: watchdog_timeout, default: "10.0", description: seconds without a heartbeat before the manager kills a stalled process so that it is respawned (0 never)}
  - arg: {name: respawn_timeout, default: "30.0", description: seconds the manager waits for a lost component to come back}
  - arg: {name: reposer_rollouts, default: "96", description: model rollouts per reposer_mpc decision}
  - arg: {name: reposer_mpc_params, default: "$(dirname)/params/reposer_mpc.yaml", description: "reposer_mpc's parameter file (params/reposer_mpc_nominal.yaml: without the ensemble, as before 2026-12)"}
  - arg: {name: variation, default: default, description: "the sim's ranges of box size, density and friction: a file in params/variations/ (default, low_friction, large_boxes, heavy, thin, wide: all of them at once)"}
  - arg: {name: depth_sensor, default: "$(dirname)/params/depth_sensor.yaml", description: the cameras' sensor model (params/depth_perfect.yaml for perfect depth)}
  - arg: {name: service_timeout, default: "30.0", description: seconds the executive waits for any other component's answer}
  - container:
      name: reposer_mpc_container
      if: $(var compute_host)
      respawn: $(var respawn)
      respawn_window: $(var respawn_window)
      components:
        - {type: reposer_mpc::ReposerMpc, name: reposer_mpc, params_file: $(var reposer_mpc_params), params: {rollouts: $(var reposer_rollouts)}}
  - include:
      file: $(dirname)/system.yaml
      args: {reposer: reposer_mpc, respawn: $(var respawn), respawn_window: $(var respawn_window), heartbeat_timeout: $(var heartbeat_timeout),
             watchdog_timeout: $(var watchdog_timeout),
             respawn_timeout: $(var respawn_timeout), service_timeout: $(var service_timeout),
             depth_sensor: $(var depth_sensor), variation: $(var variation), cell_host: $(var cell_host), compute_host: $(var compute_host)}
