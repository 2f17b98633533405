rosbag2_bagfile_information:
  version: 9
  storage_identifier: mcap
  duration:
    nanoseconds: 17636300968
  starting_time:
    nanoseconds_since_epoch: 1797195538854649674
  message_count: 24000
  topics_with_message_count:
  - topic_metadata:
      name: /qsdc/channel/der10_to_der11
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
    message_count: 600
  - topic_metadata:
      name: /qsdc/channel/der10_to_der12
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
    message_count: 600
  - topic_metadata:
      name: /qsdc/channel/der10_to_der9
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
    message_count: 600
  - topic_metadata:
      name: /qsdc/channel/der11_to_der10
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
    message_count: 600
  - topic_metadata:
      name: /qsdc/channel/der11_to_der12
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
    message_count: 600
  - topic_metadata:
      name: /qsdc/channel/der12_to_der10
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
    message_count: 600
  - topic_metadata:
      name: /qsdc/channel/der12_to_der11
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
    message_count: 600
  - topic_metadata:
      name: /qsdc/channel/der12_to_der13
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
    message_count: 600
  - topic_metadata:
      name: /qsdc/channel/der13_to_der12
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
    message_count: 600
  - topic_metadata:
      name: /qsdc/channel/der13_to_der14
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
    message_count: 600
  - topic_metadata:
      name: /qsdc/channel/der13_to_der15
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
    message_count: 600
  - topic_metadata:
      name: /qsdc/channel/der14_to_der13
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
    message_count: 600
  - topic_metadata:
      name: /qsdc/channel/der14_to_der15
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
    message_count: 600
  - topic_metadata:
      name: /qsdc/channel/der15_to_der1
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
    message_count: 600
  - topic_metadata:
      name: /qsdc/channel/der15_to_der13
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
    message_count: 600
  - topic_metadata:
      name: /qsdc/channel/der15_to_der14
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
    message_count: 600
  - topic_metadata:
      name: /qsdc/channel/der1_to_der15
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
    message_count: 600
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
    message_count: 600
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
    message_count: 600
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
    message_count: 600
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
    message_count: 600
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
    message_count: 600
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
    message_count: 600
  - topic_metadata:
      name: /qsdc/channel/der3_to_der4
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
    message_count: 600
  - topic_metadata:
      name: /qsdc/channel/der4_to_der3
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
    message_count: 600
  - topic_metadata:
      name: /qsdc/channel/der4_to_der5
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
    message_count: 600
  - topic_metadata:
      name: /qsdc/channel/der4_to_der6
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
    message_count: 600
  - topic_metadata:
      name: /qsdc/channel/der5_to_der4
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
    message_count: 600
  - topic_metadata:
      name: /qsdc/channel/der5_to_der6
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
    message_count: 600
  - topic_metadata:
      name: /qsdc/channel/der6_to_der4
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
    message_count: 600
  - topic_metadata:
      name: /qsdc/channel/der6_to_der5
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
    message_count: 600
  - topic_metadata:
      name: /qsdc/channel/der6_to_der7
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
    message_count: 600
  - topic_metadata:
      name: /qsdc/channel/der7_to_der6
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
    message_count: 600
  - topic_metadata:
      name: /qsdc/channel/der7_to_der8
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
    message_count: 600
  - topic_metadata:
      name: /qsdc/channel/der7_to_der9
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
    message_count: 600
  - topic_metadata:
      name: /qsdc/channel/der8_to_der7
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
    message_count: 600
  - topic_metadata:
      name: /qsdc/channel/der8_to_der9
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
    message_count: 600
  - topic_metadata:
      name: /qsdc/channel/der9_to_der10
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
    message_count: 600
  - topic_metadata:
      name: /qsdc/channel/der9_to_der7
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
    message_count: 600
  - topic_metadata:
      name: /qsdc/channel/der9_to_der8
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
    message_count: 600
  compression_format: ''
  compression_mode: ''
  relative_file_paths:
  - eve_0.mcap
  files:
  - path: eve_0.mcap
    starting_time:
      nanoseconds_since_epoch: 1797195538854649674
    duration:
      nanoseconds: 17636300968
    message_count: 24000
  custom_data: null
  ros_distro: jazzy
