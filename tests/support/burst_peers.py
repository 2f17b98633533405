"""The two processes of test_udp_sockets.py's burst test: ``writer TOPICS DOMAIN`` and ``reader TOPICS DOMAIN
COUNT``, each with a run's discovery environment on one host (the loopback profile) and the run's QoS (the
writers' ``lockstep``, the recorders' keep-all ``RECORDING``).

The writer prints ``matched`` once every topic has its reader, publishes COUNT messages on each topic when a line
``go COUNT`` comes on stdin, prints ``sent``, and leaves once they are all acknowledged or stdin closes. The reader
prints ``ready`` once every topic has its writer and, once it received COUNT on each topic (or 120 s passed),
one JSON line: its counts per topic and the datagrams its UDP sockets dropped.
"""

import json
import os
import sys
import time

from timing import deadline  # this script runs from tests/support/ (its folder is on sys.path)


def main(role: str, topics: int, domain_id: int, count: int = 0) -> None:
    from qsdc_ros.plan import build_plan
    from qsdc_ros.ros.transport.discovery import discovery_environment

    os.environ.update(discovery_environment(build_plan("three-node")))
    import rclpy
    from rclpy.context import Context
    from rclpy.duration import Duration
    from rclpy.experimental import EventsExecutor
    from std_msgs.msg import String

    from qsdc_ros.ros.transport.qos import LOCKSTEP, RECORDING
    from qsdc_ros.ros.transport.udp_sockets import dropped_datagrams

    ctx = Context()
    rclpy.init(context=ctx, domain_id=domain_id)
    node = rclpy.create_node(f"qsdc_burst_{role}", context=ctx, start_parameter_services=False, enable_rosout=False)
    names = [f"/qsdc/burst/t{i}" for i in range(topics)]
    executor = EventsExecutor(context=ctx)
    executor.add_node(node)
    if role == "writer":
        pubs = [node.create_publisher(String, n, LOCKSTEP) for n in names]
        while any(p.get_subscription_count() < 1 for p in pubs):
            executor.spin_once(timeout_sec=0.05)
        print("matched", flush=True)
        line = sys.stdin.readline().split()
        msg = String(data="x" * 150)  # about a channel packet's size
        for _ in range(int(line[1])):
            for p in pubs:
                p.publish(msg)
        print("sent", flush=True)
        end = time.monotonic() + deadline(120)
        while time.monotonic() < end and not all(p.wait_for_all_acked(Duration(seconds=0.1)) for p in pubs):
            pass
        sys.stdin.read()  # until the test closes it
    else:
        counts = dict.fromkeys(names, 0)

        def count_one(name):
            counts[name] += 1

        subs = [node.create_subscription(String, n, lambda _m, n=n: count_one(n), RECORDING, raw=True)
                for n in names]
        start = dropped_datagrams()
        announced = False
        end = time.monotonic() + deadline(120)  # to match; then as long again for the burst (SIGSTOP included)
        while time.monotonic() < end and not (count and all(c >= count for c in counts.values())):
            executor.spin_once(timeout_sec=0.05)
            if not announced and all(s.get_publisher_count() >= 1 for s in subs):
                print("ready", flush=True)
                announced, end = True, time.monotonic() + deadline(240)
        print(json.dumps({"counts": counts, "dropped": dropped_datagrams() - start}), flush=True)
    node.destroy_node()
    rclpy.shutdown(context=ctx)


if __name__ == "__main__":
    main(sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), *(int(a) for a in sys.argv[4:]))
