# The demo system: a talker and a listener in two processes, a second talker to swap
# in at runtime, and the lifecycle manager that brings them up, watches their
# heartbeats and restores any that is respawned.
#   exg launch bringup/talker_demo.yaml [rate_hz:=20]
#   exg topic echo exg/chatter        exg lifecycle swap talker talker_alt
launch:
  - arg: {name: rate_hz, default: "10", description: talker messages per second}
  - arg: {name: respawn, default: "true", description: restart a container that dies}
  - container:
      name: talker_container
      respawn: $(var respawn)
      respawn_delay: 1.5
      components:
        - type: demo::Talker
          name: talker
          params: {rate_hz: $(var rate_hz), text: hello}
          remaps: {chatter: exg/chatter}
        - type: demo::Talker
          name: talker_alt
          params: {rate_hz: $(var rate_hz), text: bonjour}
          remaps: {chatter: exg/chatter}
  - container:
      name: listener_container
      respawn: $(var respawn)
      respawn_delay: 1.5
      components:
        - type: demo::Listener
          name: listener
          params_file: params/listener.yaml
          remaps: {input: exg/chatter}
  - container:
      name: manager_container
      components:
        - type: lifecycle_manager::LifecycleManager
          name: lifecycle_manager
          state: active
          params:
            components: [talker, listener]
            heartbeat_timeout_s: 1.0
