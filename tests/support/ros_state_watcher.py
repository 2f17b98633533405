"""Child process of the multi-host tests: prints every 10th /qsdc/plant/state row as one JSON line.

Usage: python ros_state_watcher.py DOMAIN_ID LIMIT_S
(started inside a test host's namespace; it stops by itself after LIMIT_S seconds or on SIGTERM)
"""

import json
import signal
import sys
import time

import rclpy
from qsdc_msgs.msg import PlantState
from rclpy.context import Context
from rclpy.executors import SingleThreadedExecutor
from rclpy.serialization import deserialize_message

from qsdc_ros.plan import topics
from qsdc_ros.ros.transport.qos import LOCKSTEP


def main() -> int:
    domain_id, limit_s = int(sys.argv[1]), float(sys.argv[2])
    stop = []
    signal.signal(signal.SIGTERM, lambda *_: stop.append(1))
    ctx = Context()
    rclpy.init(context=ctx, domain_id=domain_id)
    node = rclpy.create_node("state_watcher", context=ctx)

    def on_state(data: bytes) -> None:
        msg = deserialize_message(data, PlantState)
        if msg.step % 10 == 0:
            print(json.dumps({"step": msg.step, **dict(zip(msg.names, msg.values, strict=True))}), flush=True)

    node.create_subscription(PlantState, topics.PLANT_STATE, on_state, LOCKSTEP, raw=True)
    executor = SingleThreadedExecutor(context=ctx)
    executor.add_node(node)
    deadline = time.monotonic() + limit_s
    try:
        while not stop and time.monotonic() < deadline:
            executor.spin_once(timeout_sec=0.1)
    finally:
        executor.shutdown()
        node.destroy_node()
        rclpy.shutdown(context=ctx)
    return 0


if __name__ == "__main__":
    sys.exit(main())
