"""A DER node under test without its neighbours: a driver node stands in for DER 1's plant and neighbours."""

from __future__ import annotations

from qsdc_msgs.msg import ChannelPacket
from qsdc_msgs.msg import Command as CommandMsg
from qsdc_msgs.msg import Measurement as MeasurementMsg

from qsdc_ros.plan import topics
from qsdc_ros.ros.transport.qos import LOCKSTEP


def stand_in_for_der1_neighbours(driver, on_command=lambda msg: None) -> dict:
    """Subscriptions on ``driver`` to DER 1's command (to ``on_command``) and its links to DERs 2 and 3 of
    three-node, and publishers of its measurement and of their links to it; returns the publishers
    (``"meas"``, ``2``, ``3``)."""
    driver.create_subscription(CommandMsg, topics.command_topic(1), on_command, LOCKSTEP)
    for j in (2, 3):
        driver.create_subscription(ChannelPacket, topics.channel_topic(1, j), lambda msg: None, LOCKSTEP)
    return {"meas": driver.create_publisher(MeasurementMsg, topics.measurement_topic(1), LOCKSTEP),
            2: driver.create_publisher(ChannelPacket, topics.channel_topic(2, 1), LOCKSTEP),
            3: driver.create_publisher(ChannelPacket, topics.channel_topic(3, 1), LOCKSTEP)}
