rosbag2_bagfile_information:
  version: 9
  storage_identifier: mcap
  duration:
    nanoseconds: 45287024959
  starting_time:
    nanoseconds_since_epoch: 1797195535348503193
  message_count: 19929
  topics_with_message_count:
  - topic_metadata:
      name: /clock
      type: rosgraph_msgs/msg/Clock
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
      type_description_hash: RIHS01_692f7a66e93a3c83e71765d033b60349ba68023a8c689a79e48078bcb5c58564
    message_count: 600
  - topic_metadata:
      name: /diagnostics
      type: diagnostic_msgs/msg/DiagnosticArray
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
      type_description_hash: RIHS01_5a8a36efb05fb25070fa0fb3810290c0e6cd4862b54a8fb975a1ee8dc55a333e
    message_count: 728
  - topic_metadata:
      name: /qsdc/der1/command
      type: qsdc_msgs/msg/Command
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
      type_description_hash: RIHS01_3906dc9accd680b42b7be9bba959bcb318323283a5b48efd7084e7200c27495e
    message_count: 600
  - topic_metadata:
      name: /qsdc/der1/measurement
      type: qsdc_msgs/msg/Measurement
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
      type_description_hash: RIHS01_56a4477ac5bca3871d2557a4f69446fb737f1ee33cc960c7f1fc76f4dfd30f3b
    message_count: 600
  - topic_metadata:
      name: /qsdc/der10/command
      type: qsdc_msgs/msg/Command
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
      type_description_hash: RIHS01_3906dc9accd680b42b7be9bba959bcb318323283a5b48efd7084e7200c27495e
    message_count: 600
  - topic_metadata:
      name: /qsdc/der10/measurement
      type: qsdc_msgs/msg/Measurement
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
      type_description_hash: RIHS01_56a4477ac5bca3871d2557a4f69446fb737f1ee33cc960c7f1fc76f4dfd30f3b
    message_count: 600
  - topic_metadata:
      name: /qsdc/der11/command
      type: qsdc_msgs/msg/Command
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
      type_description_hash: RIHS01_3906dc9accd680b42b7be9bba959bcb318323283a5b48efd7084e7200c27495e
    message_count: 600
  - topic_metadata:
      name: /qsdc/der11/measurement
      type: qsdc_msgs/msg/Measurement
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
      type_description_hash: RIHS01_56a4477ac5bca3871d2557a4f69446fb737f1ee33cc960c7f1fc76f4dfd30f3b
    message_count: 600
  - topic_metadata:
      name: /qsdc/der12/command
      type: qsdc_msgs/msg/Command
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
      type_description_hash: RIHS01_3906dc9accd680b42b7be9bba959bcb318323283a5b48efd7084e7200c27495e
    message_count: 600
  - topic_metadata:
      name: /qsdc/der12/measurement
      type: qsdc_msgs/msg/Measurement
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
      type_description_hash: RIHS01_56a4477ac5bca3871d2557a4f69446fb737f1ee33cc960c7f1fc76f4dfd30f3b
    message_count: 600
  - topic_metadata:
      name: /qsdc/der13/command
      type: qsdc_msgs/msg/Command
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
      type_description_hash: RIHS01_3906dc9accd680b42b7be9bba959bcb318323283a5b48efd7084e7200c27495e
    message_count: 600
  - topic_metadata:
      name: /qsdc/der13/measurement
      type: qsdc_msgs/msg/Measurement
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
      type_description_hash: RIHS01_56a4477ac5bca3871d2557a4f69446fb737f1ee33cc960c7f1fc76f4dfd30f3b
    message_count: 600
  - topic_metadata:
      name: /qsdc/der14/command
      type: qsdc_msgs/msg/Command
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
      type_description_hash: RIHS01_3906dc9accd680b42b7be9bba959bcb318323283a5b48efd7084e7200c27495e
    message_count: 600
  - topic_metadata:
      name: /qsdc/der14/measurement
      type: qsdc_msgs/msg/Measurement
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
      type_description_hash: RIHS01_56a4477ac5bca3871d2557a4f69446fb737f1ee33cc960c7f1fc76f4dfd30f3b
    message_count: 600
  - topic_metadata:
      name: /qsdc/der15/command
      type: qsdc_msgs/msg/Command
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
      type_description_hash: RIHS01_3906dc9accd680b42b7be9bba959bcb318323283a5b48efd7084e7200c27495e
    message_count: 600
  - topic_metadata:
      name: /qsdc/der15/measurement
      type: qsdc_msgs/msg/Measurement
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
      type_description_hash: RIHS01_56a4477ac5bca3871d2557a4f69446fb737f1ee33cc960c7f1fc76f4dfd30f3b
    message_count: 600
  - topic_metadata:
      name: /qsdc/der2/command
      type: qsdc_msgs/msg/Command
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
      type_description_hash: RIHS01_3906dc9accd680b42b7be9bba959bcb318323283a5b48efd7084e7200c27495e
    message_count: 600
  - topic_metadata:
      name: /qsdc/der2/measurement
      type: qsdc_msgs/msg/Measurement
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
      type_description_hash: RIHS01_56a4477ac5bca3871d2557a4f69446fb737f1ee33cc960c7f1fc76f4dfd30f3b
    message_count: 600
  - topic_metadata:
      name: /qsdc/der3/command
      type: qsdc_msgs/msg/Command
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
      type_description_hash: RIHS01_3906dc9accd680b42b7be9bba959bcb318323283a5b48efd7084e7200c27495e
    message_count: 600
  - topic_metadata:
      name: /qsdc/der3/measurement
      type: qsdc_msgs/msg/Measurement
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
      type_description_hash: RIHS01_56a4477ac5bca3871d2557a4f69446fb737f1ee33cc960c7f1fc76f4dfd30f3b
    message_count: 600
  - topic_metadata:
      name: /qsdc/der4/command
      type: qsdc_msgs/msg/Command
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
      type_description_hash: RIHS01_3906dc9accd680b42b7be9bba959bcb318323283a5b48efd7084e7200c27495e
    message_count: 600
  - topic_metadata:
      name: /qsdc/der4/measurement
      type: qsdc_msgs/msg/Measurement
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
      type_description_hash: RIHS01_56a4477ac5bca3871d2557a4f69446fb737f1ee33cc960c7f1fc76f4dfd30f3b
    message_count: 600
  - topic_metadata:
      name: /qsdc/der5/command
      type: qsdc_msgs/msg/Command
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
      type_description_hash: RIHS01_3906dc9accd680b42b7be9bba959bcb318323283a5b48efd7084e7200c27495e
    message_count: 600
  - topic_metadata:
      name: /qsdc/der5/measurement
      type: qsdc_msgs/msg/Measurement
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
      type_description_hash: RIHS01_56a4477ac5bca3871d2557a4f69446fb737f1ee33cc960c7f1fc76f4dfd30f3b
    message_count: 600
  - topic_metadata:
      name: /qsdc/der6/command
      type: qsdc_msgs/msg/Command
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
      type_description_hash: RIHS01_3906dc9accd680b42b7be9bba959bcb318323283a5b48efd7084e7200c27495e
    message_count: 600
  - topic_metadata:
      name: /qsdc/der6/measurement
      type: qsdc_msgs/msg/Measurement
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
      type_description_hash: RIHS01_56a4477ac5bca3871d2557a4f69446fb737f1ee33cc960c7f1fc76f4dfd30f3b
    message_count: 600
  - topic_metadata:
      name: /qsdc/der7/command
      type: qsdc_msgs/msg/Command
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
      type_description_hash: RIHS01_3906dc9accd680b42b7be9bba959bcb318323283a5b48efd7084e7200c27495e
    message_count: 600
  - topic_metadata:
      name: /qsdc/der7/measurement
      type: qsdc_msgs/msg/Measurement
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
      type_description_hash: RIHS01_56a4477ac5bca3871d2557a4f69446fb737f1ee33cc960c7f1fc76f4dfd30f3b
    message_count: 600
  - topic_metadata:
      name: /qsdc/der8/command
      type: qsdc_msgs/msg/Command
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
      type_description_hash: RIHS01_3906dc9accd680b42b7be9bba959bcb318323283a5b48efd7084e7200c27495e
    message_count: 600
  - topic_metadata:
      name: /qsdc/der8/measurement
      type: qsdc_msgs/msg/Measurement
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
      type_description_hash: RIHS01_56a4477ac5bca3871d2557a4f69446fb737f1ee33cc960c7f1fc76f4dfd30f3b
    message_count: 600
  - topic_metadata:
      name: /qsdc/der9/command
      type: qsdc_msgs/msg/Command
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
      type_description_hash: RIHS01_3906dc9accd680b42b7be9bba959bcb318323283a5b48efd7084e7200c27495e
    message_count: 600
  - topic_metadata:
      name: /qsdc/der9/measurement
      type: qsdc_msgs/msg/Measurement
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
      type_description_hash: RIHS01_56a4477ac5bca3871d2557a4f69446fb737f1ee33cc960c7f1fc76f4dfd30f3b
    message_count: 600
  - topic_metadata:
      name: /qsdc/plant/state
      type: qsdc_msgs/msg/PlantState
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
      type_description_hash: RIHS01_f10a050b7a0feebd624c753df738cfbb6aa2b54a90c3c86a1dc7574bad3477c4
    message_count: 601
  compression_format: ''
  compression_mode: ''
  relative_file_paths:
  - run_0.mcap
  files:
  - path: run_0.mcap
    starting_time:
      nanoseconds_since_epoch: 1797195535348503193
    duration:
      nanoseconds: 45287024959
    message_count: 19929
  custom_data: null
  ros_distro: jazzy
