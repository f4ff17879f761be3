# The whole system in one process, without the lifecycle manager: the quickest to
# start.  exg eval --launch bringup/eval.yaml  (the default is bringup/demo.yaml)
launch:
  - arg: {name: reposer_mpc_params, default: "$(dirname)/params/reposer_mpc.yaml", description: "reposer_mpc's parameter file (params/reposer_mpc_nominal.yaml: without the ensemble, as before 2026-12)"}
  - arg: {name: variation, default: default, description: "the sim's ranges of box size, density and friction: a file in params/variations/ (default, low_friction, large_boxes, heavy, thin, wide: all of them at once)"}
  - arg: {name: depth_sensor, default: "$(dirname)/params/depth_sensor.yaml", description: the cameras' sensor model (params/depth_perfect.yaml for perfect depth)}
  - container:
      name: eval_container
      components:
        - {type: sim::Sim, name: sim, params_file: "$(dirname)/params/variations/$(var variation).yaml", state: active, params: {publish_rate_hz: 0, depth_sensor_file: $(var depth_sensor)}}
        - {type: perception::Perception, name: perception, state: active, params: {estimate_on_topic: false, depth_sensor_file: $(var depth_sensor)}}
        - {type: grasping::Grasping, name: grasping, state: active}
        - {type: pose_reasoner::PoseReasoner, name: pose_reasoner, state: active}
        - {type: motion::Motion, name: motion, state: active}
        - {type: reposer_mpc::ReposerMpc, name: reposer_mpc, params_file: $(var reposer_mpc_params), state: active}
        - {type: executive::Executive, name: executive, state: active}
