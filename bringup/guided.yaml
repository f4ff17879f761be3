# bringup/demo.yaml with reposer_guided re-posing in place of reposer_mpc: the critic of
# the policy in $(var checkpoint) ranks the pushes, reposer_mpc's model checks the best
# $(var candidates).
#   exg eval --reposer guided --episodes 200          (exg eval takes this file for it)
#   exg eval --launch bringup/guided.yaml --launch-arg candidates:=16 --reposer guided
launch:
  - arg: {name: cell_host, default: "true", description: "run the robot cell's share: sim, executive, lifecycle manager"}
  - arg: {name: compute_host, default: "true", description: "run the seeing and planning share: perception, grasping, pose reasoner, motion, the reposer"}
  - arg: {name: checkpoint, default: "$(dirname)/../models/policies/learned.pt", description: the policy whose critic reposer_guided asks}
  - arg: {name: candidates, default: "6", description: "the critic's best pushes rolled out in the model"}
  - arg: {name: robust_candidates, default: "4", description: "the best of those re-scored in the ensemble's other models"}
  - arg: {name: search_rollouts, default: "0", description: "rollouts in all of a search that goes on from the critic's pushes (0: none, those pushes alone)"}
  - arg: {name: fallback_rollouts, default: "40", description: "without the search: rollouts of a search when none of the critic's pushes can be carried out (0: none)"}
  - arg: {name: two_push_rollouts, default: "48", description: "two-push sequences searched once a step got the box no nearer the goal and the best of the critic's pushes would not either (0: none)"}
  - arg: {name: tip_length, default: "0.3", description: "how far the tips at the critic's points push into the face and up (m)"}
  - arg: {name: rollout_speedup, default: "2.0", description: "the model's hand pushes this many times faster than the executive will (1: as executed)"}
  - arg: {name: friction_cone, default: pyramidal, description: "the model's friction cone: pyramidal (cheaper to step) or the sim's elliptic"}
  - arg: {name: respawn, default: "true", description: restart a process that dies}
  - arg: {name: respawn_window, default: "10.0", description: seconds a process must run to count as started well (five deaths in a row each sooner and it is not started again)}
  - arg: {name: heartbeat_timeout, default: "2.0", description: seconds without a heartbeat before a component is lost}
  - arg: {name: watchdog_timeout, default: "10.0", description: seconds without a heartbeat before the manager kills a stalled process so that it is respawned (0 never)}
  - arg: {name: respawn_timeout, default: "30.0", description: seconds the manager waits for a lost component to come back}
  - arg: {name: variation, default: default, description: "the sim's ranges of box size, density and friction: a file in params/variations/ (default, low_friction, large_boxes, heavy, thin, wide: all of them at once)"}
  - arg: {name: depth_sensor, default: "$(dirname)/params/depth_sensor.yaml", description: the cameras' sensor model (params/depth_perfect.yaml for perfect depth)}
  - arg: {name: service_timeout, default: "30.0", description: seconds the executive waits for any other component's answer}
  - container:
      name: reposer_guided_container
      if: $(var compute_host)
      respawn: $(var respawn)
      respawn_window: $(var respawn_window)
      components:
        - {type: reposer_guided::ReposerGuided, name: reposer_guided, params: {checkpoint: $(var checkpoint), candidates: $(var candidates), robust_candidates: $(var robust_candidates), search_rollouts: $(var search_rollouts), fallback_rollouts: $(var fallback_rollouts),
                   two_push_rollouts: $(var two_push_rollouts), rollout_speedup: $(var rollout_speedup), friction_cone: $(var friction_cone),
                   tip_length_m: $(var tip_length)}}
  - include:
      file: $(dirname)/system.yaml
      args: {reposer: reposer_guided, respawn: $(var respawn), respawn_window: $(var respawn_window), heartbeat_timeout: $(var heartbeat_timeout),
             watchdog_timeout: $(var watchdog_timeout),
             respawn_timeout: $(var respawn_timeout), service_timeout: $(var service_timeout),
             depth_sensor: $(var depth_sensor), variation: $(var variation), cell_host: $(var cell_host), compute_host: $(var compute_host)}
