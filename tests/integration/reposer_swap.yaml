# The system with two reposers, one serving: the lifecycle manager swaps them at
# runtime (tests/integration/reposer_swap_test.cpp).
launch:
  - container:
      name: swap_container
      components:
        - {type: sim::Sim, name: sim, state: active, params: {publish_rate_hz: 0}}
        - {type: perception::Perception, name: perception, state: active, params: {estimate_on_topic: false}}
        - {type: grasping::Grasping, name: grasping, state: active}
        - {type: pose_reasoner::PoseReasoner, name: pose_reasoner, state: active}
        - {type: motion::Motion, name: motion, state: active}
        - {type: executive::Executive, name: executive, state: active, params: {max_steps: 1}}
        - {type: reposer_mpc::ReposerMpc, name: reposer_mpc, params: {rollouts: 64}}
        - {type: reposer_mpc::ReposerMpc, name: reposer_mpc_alt, state: inactive, params: {rollouts: 64}}
        - type: lifecycle_manager::LifecycleManager
          name: lifecycle_manager
          state: active
          params: {components: [reposer_mpc]}
