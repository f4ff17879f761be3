# Perception and nothing else, with the parameters bringup/system.yaml gives it: what a
# recorded episode's perceive requests are played back into (bag_replay_test).
launch:
  - container:
      name: perception_container
      components:
        - type: perception::Perception
          name: perception
          state: active
          params: {estimate_on_topic: false, depth_sensor_file: $(dirname)/../../bringup/params/depth_sensor.yaml}
