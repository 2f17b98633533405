# qsdc run plan: three-node with qsdc, 3 DER nodes in 6 processes on 1 host(s).
# Run it with `qsdc run --plan FILE` (one host) or `qsdc host --plan FILE --name HOST` (each host).
version: 1
run_id: b0762963
scenario: three-node
controller: qsdc
settings: {}
ros: {domain_id: 23, discovery: localhost, executor: events}
lockstep: {timeout: 2.0, neighbour_timeout: 1.0, startup_timeout: 120.0, realtime: false}
keystore: null
output: null
hosts:
  local: {}
processes:
  plant: {host: local, nodes: [plant]}
  eavesdropper: {host: local, nodes: [eavesdropper]}
  recorder: {host: local, nodes: [recorder]}
  der1: {host: local, nodes: [der1]}
  der2: {host: local, nodes: [der2]}
  der3: {host: local, nodes: [der3]}
nodes:
  plant: {role: plant}
  der1: {role: der, der_id: 1}
  der2: {role: der, der_id: 2}
  der3: {role: der, der_id: 3}
  eavesdropper: {role: eavesdropper, file: eve}
  recorder: {role: recorder, file: run}
topics:
  /qsdc/der1/measurement: {type: qsdc_msgs/msg/Measurement, qos: lockstep, kind: measurement, der: 1, writers: [plant], readers: [der1, recorder]}
  /qsdc/der1/command: {type: qsdc_msgs/msg/Command, qos: lockstep, kind: command, der: 1, writers: [der1], readers: [plant, recorder]}
  /qsdc/der2/measurement: {type: qsdc_msgs/msg/Measurement, qos: lockstep, kind: measurement, der: 2, writers: [plant], readers: [der2, recorder]}
  /qsdc/der2/command: {type: qsdc_msgs/msg/Command, qos: lockstep, kind: command, der: 2, writers: [der2], readers: [plant, recorder]}
  /qsdc/der3/measurement: {type: qsdc_msgs/msg/Measurement, qos: lockstep, kind: measurement, der: 3, writers: [plant], readers: [der3, recorder]}
  /qsdc/der3/command: {type: qsdc_msgs/msg/Command, qos: lockstep, kind: command, der: 3, writers: [der3], readers: [plant, recorder]}
  /clock: {type: rosgraph_msgs/msg/Clock, qos: lockstep, kind: clock, writers: [plant], readers: [recorder]}
  /qsdc/plant/state: {type: qsdc_msgs/msg/PlantState, qos: lockstep, kind: state, writers: [plant], readers: [recorder]}
  /qsdc/ready: {type: std_msgs/msg/String, qos: latched, kind: ready, writers: [der1, der2, der3, eavesdropper, recorder], readers: [plant]}
  /qsdc/run_end: {type: std_msgs/msg/String, qos: latched, kind: run_end, writers: [plant], readers: []}
  /diagnostics: {type: diagnostic_msgs/msg/DiagnosticArray, qos: lockstep, kind: diagnostics, writers: [plant, der1, der2, der3, eavesdropper, recorder], readers: [recorder]}
  /qsdc/channel/der1_to_der2: {type: qsdc_msgs/msg/ChannelPacket, qos: lockstep, kind: link, link: 1>2, writers: [der1], readers: [der2, eavesdropper]}
  /qsdc/channel/der1_to_der3: {type: qsdc_msgs/msg/ChannelPacket, qos: lockstep, kind: link, link: 1>3, writers: [der1], readers: [der3, eavesdropper]}
  /qsdc/channel/der2_to_der1: {type: qsdc_msgs/msg/ChannelPacket, qos: lockstep, kind: link, link: 2>1, writers: [der2], readers: [der1, eavesdropper]}
  /qsdc/channel/der2_to_der3: {type: qsdc_msgs/msg/ChannelPacket, qos: lockstep, kind: link, link: 2>3, writers: [der2], readers: [der3, eavesdropper]}
  /qsdc/channel/der3_to_der1: {type: qsdc_msgs/msg/ChannelPacket, qos: lockstep, kind: link, link: 3>1, writers: [der3], readers: [der1, eavesdropper]}
  /qsdc/channel/der3_to_der2: {type: qsdc_msgs/msg/ChannelPacket, qos: lockstep, kind: link, link: 3>2, writers: [der3], readers: [der2, eavesdropper]}
