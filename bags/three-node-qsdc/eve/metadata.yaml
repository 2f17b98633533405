rosbag2_bagfile_information:
  version: 9
  storage_identifier: mcap
  duration:
    nanoseconds: 3382041131
  starting_time:
    nanoseconds_since_epoch: 1797195345798900078
  message_count: 6000
  topics_with_message_count:
  - topic_metadata:
      name: /qsdc/channel/der1_to_der2
      type: qsdc_msgs/msg/ChannelPacket
      serialization_format: cdr
      offered_qos_profiles:
      - history: keep_last
        depth: 100
        reliability: reliable
        durability: volatile
        deadline:
          sec: 9223372036
          nsec: 854775807
        lifespan:
          sec: 9223372036
          nsec: 854775807
        liveliness: automatic
        liveliness_lease_duration:
          sec: 9223372036
          nsec: 854775807
        avoid_ros_namespace_conventions: false
      type_description_hash: RIHS01_4fdf2c5c99c16e68172b46644983dc0a90cf36252edab65ab8d52cdd28cb1367
    message_count: 1000
  - topic_metadata:
      name: /qsdc/channel/der1_to_der3
      type: qsdc_msgs/msg/ChannelPacket
      serialization_format: cdr
      offered_qos_profiles:
      - history: keep_last
        depth: 100
        reliability: reliable
        durability: volatile
        deadline:
          sec: 9223372036
          nsec: 854775807
        lifespan:
          sec: 9223372036
          nsec: 854775807
        liveliness: automatic
        liveliness_lease_duration:
          sec: 9223372036
          nsec: 854775807
        avoid_ros_namespace_conventions: false
      type_description_hash: RIHS01_4fdf2c5c99c16e68172b46644983dc0a90cf36252edab65ab8d52cdd28cb1367
    message_count: 1000
  - topic_metadata:
      name: /qsdc/channel/der2_to_der1
      type: qsdc_msgs/msg/ChannelPacket
      serialization_format: cdr
      offered_qos_profiles:
      - history: keep_last
        depth: 100
        reliability: reliable
        durability: volatile
        deadline:
          sec: 9223372036
          nsec: 854775807
        lifespan:
          sec: 9223372036
          nsec: 854775807
        liveliness: automatic
        liveliness_lease_duration:
          sec: 9223372036
          nsec: 854775807
        avoid_ros_namespace_conventions: false
      type_description_hash: RIHS01_4fdf2c5c99c16e68172b46644983dc0a90cf36252edab65ab8d52cdd28cb1367
    message_count: 1000
  - topic_metadata:
      name: /qsdc/channel/der2_to_der3
      type: qsdc_msgs/msg/ChannelPacket
      serialization_format: cdr
      offered_qos_profiles:
      - history: keep_last
        depth: 100
        reliability: reliable
        durability: volatile
        deadline:
          sec: 9223372036
          nsec: 854775807
        lifespan:
          sec: 9223372036
          nsec: 854775807
        liveliness: automatic
        liveliness_lease_duration:
          sec: 9223372036
          nsec: 854775807
        avoid_ros_namespace_conventions: false
      type_description_hash: RIHS01_4fdf2c5c99c16e68172b46644983dc0a90cf36252edab65ab8d52cdd28cb1367
    message_count: 1000
  - topic_metadata:
      name: /qsdc/channel/der3_to_der1
      type: qsdc_msgs/msg/ChannelPacket
      serialization_format: cdr
      offered_qos_profiles:
      - history: keep_last
        depth: 100
        reliability: reliable
        durability: volatile
        deadline:
          sec: 9223372036
          nsec: 854775807
        lifespan:
          sec: 9223372036
          nsec: 854775807
        liveliness: automatic
        liveliness_lease_duration:
          sec: 9223372036
          nsec: 854775807
        avoid_ros_namespace_conventions: false
      type_description_hash: RIHS01_4fdf2c5c99c16e68172b46644983dc0a90cf36252edab65ab8d52cdd28cb1367
    message_count: 1000
  - topic_metadata:
      name: /qsdc/channel/der3_to_der2
      type: qsdc_msgs/msg/ChannelPacket
      serialization_format: cdr
      offered_qos_profiles:
      - history: keep_last
        depth: 100
        reliability: reliable
        durability: volatile
        deadline:
          sec: 9223372036
          nsec: 854775807
        lifespan:
          sec: 9223372036
          nsec: 854775807
        liveliness: automatic
        liveliness_lease_duration:
          sec: 9223372036
          nsec: 854775807
        avoid_ros_namespace_conventions: false
      type_description_hash: RIHS01_4fdf2c5c99c16e68172b46644983dc0a90cf36252edab65ab8d52cdd28cb1367
    message_count: 1000
  compression_format: ''
  compression_mode: ''
  relative_file_paths:
  - eve_0.mcap
  files:
  - path: eve_0.mcap
    starting_time:
      nanoseconds_since_epoch: 1797195345798900078
    duration:
      nanoseconds: 3382041131
    message_count: 6000
  custom_data: null
  ros_distro: jazzy
