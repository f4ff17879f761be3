# exgrasp components whose inputs come only through Fast DDS (fastdds_interop_test):
# the relays carry exg/chatter to exg/fastdds/chatter and exg/sim/points to
# exg/fastdds/points, which the listener and perception read.
launch:
  - container:
      name: fastdds_interop_container
      components:
        - type: demo::Talker
          name: talker
          state: active
          params: {rate_hz: 20, text: hello}
          remaps: {chatter: exg/chatter}
        - type: demo::Listener
          name: listener
          state: active
          remaps: {input: exg/fastdds/chatter}
        - type: sim::Sim
          name: sim
          state: active
          params: {publish_rate_hz: 2}
        - type: perception::Perception
          name: perception
          state: active
          params: {depth_sensor_file: $(dirname)/../../bringup/params/depth_sensor.yaml}
          remaps: {points: exg/fastdds/points}
