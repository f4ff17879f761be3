# The system with three reposers, reposer_mpc serving, reposer_learned (with the policy
# in $(var checkpoint)) and reposer_guided (its critic) inactive: the lifecycle manager
# swaps them at runtime (tests/integration/learned_swap_test.cpp).
launch:
  - arg: {name: checkpoint, description: the trained policy reposer_learned loads}
  - container:
      name: learned_swap_container
      components:
        - {type: sim::Sim, name: sim, state: active, params: {publish_rate_hz: 0}}
        - {type: perception::Perception, name: perception, state: active, params: {estimate_on_topic: false}}
        - {type: grasping::Grasping, name: grasping, state: active}
        - {type: pose_reasoner::PoseReasoner, name: pose_reasoner, state: active}
        - {type: motion::Motion, name: motion, state: active}
        - {type: executive::Executive, name: executive, state: active, params: {max_steps: 2}}
        - {type: reposer_mpc::ReposerMpc, name: reposer_mpc, params: {rollouts: 64}}
        - {type: reposer_learned::ReposerLearned, name: reposer_learned, state: inactive,
           params: {checkpoint: $(var checkpoint)}}
        - {type: reposer_guided::ReposerGuided, name: reposer_guided, state: inactive,
           params: {checkpoint: $(var checkpoint), candidates: 4, robust_candidates: 2}}
        - type: lifecycle_manager::LifecycleManager
          name: lifecycle_manager
          state: active
          params: {components: [reposer_mpc]}
