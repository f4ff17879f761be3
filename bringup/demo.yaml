# The whole system, one component per process, brought up in order by the lifecycle
# manager (which also watches them and restores any that is respawned).
#   exg launch bringup/demo.yaml        then, e.g.:  exg lifecycle list
# `make demo` runs seeded episodes on it with exg eval and writes the report.
launch:
  - arg: {name: respawn, default: "true", description: restart a process that dies}
  - container:
      name: sim_container
      respawn: $(var respawn)
      components:
        - {type: sim::Sim, name: sim, params: {publish_rate_hz: 0}}
  - container:
      name: perception_container
      respawn: $(var respawn)
      components:
        - {type: perception::Perception, name: perception, params: {estimate_on_topic: false}}
  - container:
      name: grasping_container
      respawn: $(var respawn)
      components:
        - {type: grasping::Grasping, name: grasping}
  - container:
      name: pose_reasoner_container
      respawn: $(var respawn)
      components:
        - {type: pose_reasoner::PoseReasoner, name: pose_reasoner}
  - container:
      name: motion_container
      respawn: $(var respawn)
      components:
        - {type: motion::Motion, name: motion}
  - container:
      name: reposer_mpc_container
      respawn: $(var respawn)
      components:
        - {type: reposer_mpc::ReposerMpc, name: reposer_mpc}
  - container:
      name: executive_container
      respawn: $(var respawn)
      components:
        - {type: executive::Executive, name: executive}
  - container:
      name: manager_container
      components:
        - type: lifecycle_manager::LifecycleManager
          name: lifecycle_manager
          state: active
          params:
            components: [sim, perception, grasping, pose_reasoner, motion, reposer_mpc, executive]
            heartbeat_timeout_s: 2.0
