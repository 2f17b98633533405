# qsdc run plan: bags/ac-step-load-short.yaml with qsdc, 15 DER nodes in 18 processes on 1 host(s).
# Run it with `qsdc run --plan FILE` (one host) or `qsdc host --plan FILE --name HOST` (each host).
version: 1
run_id: 0b45e915
scenario: bags/ac-step-load-short.yaml
controller: qsdc
settings: {}
ros: {domain_id: 92, discovery: localhost, executor: events}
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
  der4: {host: local, nodes: [der4]}
  der5: {host: local, nodes: [der5]}
  der6: {host: local, nodes: [der6]}
  der7: {host: local, nodes: [der7]}
  der8: {host: local, nodes: [der8]}
  der9: {host: local, nodes: [der9]}
  der10: {host: local, nodes: [der10]}
  der11: {host: local, nodes: [der11]}
  der12: {host: local, nodes: [der12]}
  der13: {host: local, nodes: [der13]}
  der14: {host: local, nodes: [der14]}
  der15: {host: local, nodes: [der15]}
nodes:
  plant: {role: plant}
  der1: {role: der, der_id: 1}
  der2: {role: der, der_id: 2}
  der3: {role: der, der_id: 3}
  der4: {role: der, der_id: 4}
  der5: {role: der, der_id: 5}
  der6: {role: der, der_id: 6}
  der7: {role: der, der_id: 7}
  der8: {role: der, der_id: 8}
  der9: {role: der, der_id: 9}
  der10: {role: der, der_id: 10}
  der11: {role: der, der_id: 11}
  der12: {role: der, der_id: 12}
  der13: {role: der, der_id: 13}
  der14: {role: der, der_id: 14}
  der15: {role: der, der_id: 15}
  eavesdropper: {role: eavesdropper, file: eve}
  recorder: {role: recorder, file: run}
topics:
  /qsdc/der1/measurement: {type: qsdc_msgs/msg/Measurement, qos: lockstep, kind: measurement, der: 1, writers: [plant], readers: [der1, recorder]}
  /qsdc/der1/command: {type: qsdc_msgs/msg/Command, qos: lockstep, kind: command, der: 1, writers: [der1], readers: [plant, recorder]}
  /qsdc/der2/measurement: {type: qsdc_msgs/msg/Measurement, qos: lockstep, kind: measurement, der: 2, writers: [plant], readers: [der2, recorder]}
  /qsdc/der2/command: {type: qsdc_msgs/msg/Command, qos: lockstep, kind: command, der: 2, writers: [der2], readers: [plant, recorder]}
  /qsdc/der3/measurement: {type: qsdc_msgs/msg/Measurement, qos: lockstep, kind: measurement, der: 3, writers: [plant], readers: [der3, recorder]}
  /qsdc/der3/command: {type: qsdc_msgs/msg/Command, qos: lockstep, kind: command, der: 3, writers: [der3], readers: [plant, recorder]}
  /qsdc/der4/measurement: {type: qsdc_msgs/msg/Measurement, qos: lockstep, kind: measurement, der: 4, writers: [plant], readers: [der4, recorder]}
  /qsdc/der4/command: {type: qsdc_msgs/msg/Command, qos: lockstep, kind: command, der: 4, writers: [der4], readers: [plant, recorder]}
  /qsdc/der5/measurement: {type: qsdc_msgs/msg/Measurement, qos: lockstep, kind: measurement, der: 5, writers: [plant], readers: [der5, recorder]}
  /qsdc/der5/command: {type: qsdc_msgs/msg/Command, qos: lockstep, kind: command, der: 5, writers: [der5], readers: [plant, recorder]}
  /qsdc/der6/measurement: {type: qsdc_msgs/msg/Measurement, qos: lockstep, kind: measurement, der: 6, writers: [plant], readers: [der6, recorder]}
  /qsdc/der6/command: {type: qsdc_msgs/msg/Command, qos: lockstep, kind: command, der: 6, writers: [der6], readers: [plant, recorder]}
  /qsdc/der7/measurement: {type: qsdc_msgs/msg/Measurement, qos: lockstep, kind: measurement, der: 7, writers: [plant], readers: [der7, recorder]}
  /qsdc/der7/command: {type: qsdc_msgs/msg/Command, qos: lockstep, kind: command, der: 7, writers: [der7], readers: [plant, recorder]}
  /qsdc/der8/measurement: {type: qsdc_msgs/msg/Measurement, qos: lockstep, kind: measurement, der: 8, writers: [plant], readers: [der8, recorder]}
  /qsdc/der8/command: {type: qsdc_msgs/msg/Command, qos: lockstep, kind: command, der: 8, writers: [der8], readers: [plant, recorder]}
  /qsdc/der9/measurement: {type: qsdc_msgs/msg/Measurement, qos: lockstep, kind: measurement, der: 9, writers: [plant], readers: [der9, recorder]}
  /qsdc/der9/command: {type: qsdc_msgs/msg/Command, qos: lockstep, kind: command, der: 9, writers: [der9], readers: [plant, recorder]}
  /qsdc/der10/measurement: {type: qsdc_msgs/msg/Measurement, qos: lockstep, kind: measurement, der: 10, writers: [plant], readers: [der10, recorder]}
  /qsdc/der10/command: {type: qsdc_msgs/msg/Command, qos: lockstep, kind: command, der: 10, writers: [der10], readers: [plant, recorder]}
  /qsdc/der11/measurement: {type: qsdc_msgs/msg/Measurement, qos: lockstep, kind: measurement, der: 11, writers: [plant], readers: [der11, recorder]}
  /qsdc/der11/command: {type: qsdc_msgs/msg/Command, qos: lockstep, kind: command, der: 11, writers: [der11], readers: [plant, recorder]}
  /qsdc/der12/measurement: {type: qsdc_msgs/msg/Measurement, qos: lockstep, kind: measurement, der: 12, writers: [plant], readers: [der12, recorder]}
  /qsdc/der12/command: {type: qsdc_msgs/msg/Command, qos: lockstep, kind: command, der: 12, writers: [der12], readers: [plant, recorder]}
  /qsdc/der13/measurement: {type: qsdc_msgs/msg/Measurement, qos: lockstep, kind: measurement, der: 13, writers: [plant], readers: [der13, recorder]}
  /qsdc/der13/command: {type: qsdc_msgs/msg/Command, qos: lockstep, kind: command, der: 13, writers: [der13], readers: [plant, recorder]}
  /qsdc/der14/measurement: {type: qsdc_msgs/msg/Measurement, qos: lockstep, kind: measurement, der: 14, writers: [plant], readers: [der14, recorder]}
  /qsdc/der14/command: {type: qsdc_msgs/msg/Command, qos: lockstep, kind: command, der: 14, writers: [der14], readers: [plant, recorder]}
  /qsdc/der15/measurement: {type: qsdc_msgs/msg/Measurement, qos: lockstep, kind: measurement, der: 15, writers: [plant], readers: [der15, recorder]}
  /qsdc/der15/command: {type: qsdc_msgs/msg/Command, qos: lockstep, kind: command, der: 15, writers: [der15], readers: [plant, recorder]}
  /clock: {type: rosgraph_msgs/msg/Clock, qos: lockstep, kind: clock, writers: [plant], readers: [recorder]}
  /qsdc/plant/state: {type: qsdc_msgs/msg/PlantState, qos: lockstep, kind: state, writers: [plant], readers: [recorder]}
  /qsdc/ready: {type: std_msgs/msg/String, qos: latched, kind: ready, writers: [der1, der2, der3, der4, der5, der6, der7, der8, der9, der10, der11, der12, der13, der14, der15, eavesdropper, recorder], readers: [plant]}
  /qsdc/run_end: {type: std_msgs/msg/String, qos: latched, kind: run_end, writers: [plant], readers: []}
  /diagnostics: {type: diagnostic_msgs/msg/DiagnosticArray, qos: lockstep, kind: diagnostics, writers: [plant, der1, der2, der3, der4, der5, der6, der7, der8, der9, der10, der11, der12, der13, der14, der15, eavesdropper, recorder], readers: [recorder]}
  /qsdc/channel/der1_to_der2: {type: qsdc_msgs/msg/ChannelPacket, qos: lockstep, kind: link, link: 1>2, writers: [der1], readers: [der2, eavesdropper]}
  /qsdc/channel/der1_to_der3: {type: qsdc_msgs/msg/ChannelPacket, qos: lockstep, kind: link, link: 1>3, writers: [der1], readers: [der3, eavesdropper]}
  /qsdc/channel/der1_to_der15: {type: qsdc_msgs/msg/ChannelPacket, qos: lockstep, kind: link, link: 1>15, writers: [der1], readers: [der15, eavesdropper]}
  /qsdc/channel/der2_to_der1: {type: qsdc_msgs/msg/ChannelPacket, qos: lockstep, kind: link, link: 2>1, writers: [der2], readers: [der1, eavesdropper]}
  /qsdc/channel/der2_to_der3: {type: qsdc_msgs/msg/ChannelPacket, qos: lockstep, kind: link, link: 2>3, writers: [der2], readers: [der3, eavesdropper]}
  /qsdc/channel/der3_to_der1: {type: qsdc_msgs/msg/ChannelPacket, qos: lockstep, kind: link, link: 3>1, writers: [der3], readers: [der1, eavesdropper]}
  /qsdc/channel/der3_to_der2: {type: qsdc_msgs/msg/ChannelPacket, qos: lockstep, kind: link, link: 3>2, writers: [der3], readers: [der2, eavesdropper]}
  /qsdc/channel/der3_to_der4: {type: qsdc_msgs/msg/ChannelPacket, qos: lockstep, kind: link, link: 3>4, writers: [der3], readers: [der4, eavesdropper]}
  /qsdc/channel/der4_to_der3: {type: qsdc_msgs/msg/ChannelPacket, qos: lockstep, kind: link, link: 4>3, writers: [der4], readers: [der3, eavesdropper]}
  /qsdc/channel/der4_to_der5: {type: qsdc_msgs/msg/ChannelPacket, qos: lockstep, kind: link, link: 4>5, writers: [der4], readers: [der5, eavesdropper]}
  /qsdc/channel/der4_to_der6: {type: qsdc_msgs/msg/ChannelPacket, qos: lockstep, kind: link, link: 4>6, writers: [der4], readers: [der6, eavesdropper]}
  /qsdc/channel/der5_to_der4: {type: qsdc_msgs/msg/ChannelPacket, qos: lockstep, kind: link, link: 5>4, writers: [der5], readers: [der4, eavesdropper]}
  /qsdc/channel/der5_to_der6: {type: qsdc_msgs/msg/ChannelPacket, qos: lockstep, kind: link, link: 5>6, writers: [der5], readers: [der6, eavesdropper]}
  /qsdc/channel/der6_to_der4: {type: qsdc_msgs/msg/ChannelPacket, qos: lockstep, kind: link, link: 6>4, writers: [der6], readers: [der4, eavesdropper]}
  /qsdc/channel/der6_to_der5: {type: qsdc_msgs/msg/ChannelPacket, qos: lockstep, kind: link, link: 6>5, writers: [der6], readers: [der5, eavesdropper]}
  /qsdc/channel/der6_to_der7: {type: qsdc_msgs/msg/ChannelPacket, qos: lockstep, kind: link, link: 6>7, writers: [der6], readers: [der7, eavesdropper]}
  /qsdc/channel/der7_to_der6: {type: qsdc_msgs/msg/ChannelPacket, qos: lockstep, kind: link, link: 7>6, writers: [der7], readers: [der6, eavesdropper]}
  /qsdc/channel/der7_to_der8: {type: qsdc_msgs/msg/ChannelPacket, qos: lockstep, kind: link, link: 7>8, writers: [der7], readers: [der8, eavesdropper]}
  /qsdc/channel/der7_to_der9: {type: qsdc_msgs/msg/ChannelPacket, qos: lockstep, kind: link, link: 7>9, writers: [der7], readers: [der9, eavesdropper]}
  /qsdc/channel/der8_to_der7: {type: qsdc_msgs/msg/ChannelPacket, qos: lockstep, kind: link, link: 8>7, writers: [der8], readers: [der7, eavesdropper]}
  /qsdc/channel/der8_to_der9: {type: qsdc_msgs/msg/ChannelPacket, qos: lockstep, kind: link, link: 8>9, writers: [der8], readers: [der9, eavesdropper]}
  /qsdc/channel/der9_to_der7: {type: qsdc_msgs/msg/ChannelPacket, qos: lockstep, kind: link, link: 9>7, writers: [der9], readers: [der7, eavesdropper]}
  /qsdc/channel/der9_to_der8: {type: qsdc_msgs/msg/ChannelPacket, qos: lockstep, kind: link, link: 9>8, writers: [der9], readers: [der8, eavesdropper]}
  /qsdc/channel/der9_to_der10: {type: qsdc_msgs/msg/ChannelPacket, qos: lockstep, kind: link, link: 9>10, writers: [der9], readers: [der10, eavesdropper]}
  /qsdc/channel/der10_to_der9: {type: qsdc_msgs/msg/ChannelPacket, qos: lockstep, kind: link, link: 10>9, writers: [der10], readers: [der9, eavesdropper]}
  /qsdc/channel/der10_to_der11: {type: qsdc_msgs/msg/ChannelPacket, qos: lockstep, kind: link, link: 10>11, writers: [der10], readers: [der11, eavesdropper]}
  /qsdc/channel/der10_to_der12: {type: qsdc_msgs/msg/ChannelPacket, qos: lockstep, kind: link, link: 10>12, writers: [der10], readers: [der12, eavesdropper]}
  /qsdc/channel/der11_to_der10: {type: qsdc_msgs/msg/ChannelPacket, qos: lockstep, kind: link, link: 11>10, writers: [der11], readers: [der10, eavesdropper]}
  /qsdc/channel/der11_to_der12: {type: qsdc_msgs/msg/ChannelPacket, qos: lockstep, kind: link, link: 11>12, writers: [der11], readers: [der12, eavesdropper]}
  /qsdc/channel/der12_to_der10: {type: qsdc_msgs/msg/ChannelPacket, qos: lockstep, kind: link, link: 12>10, writers: [der12], readers: [der10, eavesdropper]}
  /qsdc/channel/der12_to_der11: {type: qsdc_msgs/msg/ChannelPacket, qos: lockstep, kind: link, link: 12>11, writers: [der12], readers: [der11, eavesdropper]}
  /qsdc/channel/der12_to_der13: {type: qsdc_msgs/msg/ChannelPacket, qos: lockstep, kind: link, link: 12>13, writers: [der12], readers: [der13, eavesdropper]}
  /qsdc/channel/der13_to_der12: {type: qsdc_msgs/msg/ChannelPacket, qos: lockstep, kind: link, link: 13>12, writers: [der13], readers: [der12, eavesdropper]}
  /qsdc/channel/der13_to_der14: {type: qsdc_msgs/msg/ChannelPacket, qos: lockstep, kind: link, link: 13>14, writers: [der13], readers: [der14, eavesdropper]}
  /qsdc/channel/der13_to_der15: {type: qsdc_msgs/msg/ChannelPacket, qos: lockstep, kind: link, link: 13>15, writers: [der13], readers: [der15, eavesdropper]}
  /qsdc/channel/der14_to_der13: {type: qsdc_msgs/msg/ChannelPacket, qos: lockstep, kind: link, link: 14>13, writers: [der14], readers: [der13, eavesdropper]}
  /qsdc/channel/der14_to_der15: {type: qsdc_msgs/msg/ChannelPacket, qos: lockstep, kind: link, link: 14>15, writers: [der14], readers: [der15, eavesdropper]}
  /qsdc/channel/der15_to_der1: {type: qsdc_msgs/msg/ChannelPacket, qos: lockstep, kind: link, link: 15>1, writers: [der15], readers: [der1, eavesdropper]}
  /qsdc/channel/der15_to_der13: {type: qsdc_msgs/msg/ChannelPacket, qos: lockstep, kind: link, link: 15>13, writers: [der15], readers: [der13, eavesdropper]}
  /qsdc/channel/der15_to_der14: {type: qsdc_msgs/msg/ChannelPacket, qos: lockstep, kind: link, link: 15>14, writers: [der15], readers: [der14, eavesdropper]}
