# The whole system in one process, without the lifecycle manager: the quickest to
# start.  exg eval --launch bringup/eval.yaml  (the default is bringup/demo.yaml)
launch:
  - container:
      name: eval_container
      components:
        - {type: sim::Sim, name: sim, state: active, params: {publish_rate_hz: 0}}
        - {type: perception::Perception, name: perception, state: active, params: {estimate_on_topic: false}}
        - {type: grasping::Grasping, name: grasping, state: active}
        - {type: pose_reasoner::PoseReasoner, name: pose_reasoner, state: active}
        - {type: motion::Motion, name: motion, state: active}
        - {type: reposer_mpc::ReposerMpc, name: reposer_mpc, state: active}
        - {type: executive::Executive, name: executive, state: active}
