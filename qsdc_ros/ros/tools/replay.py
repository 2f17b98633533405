"""``qsdc replay``: republish a recording's messages on their topics, with their original relative timing."""

from __future__ import annotations

import time

import rclpy

from ..nodes.runtime import LIGHT_NODE, StopFlag, init_context, make_executor, shutdown, spin_until, wait_for_acks
from ..recording.mcap_reader import Recording
from ..transport.message_types import message_class
from ..transport.qos import LOCKSTEP

#: longest wait (s) after the last message for every reader's acknowledgement (it returns as soon as they all came)
ACK_WAIT_S = 30.0


def replay(path, rate: float = 1.0, topics=None, wait_s: float = 1.0, progress=None,
           domain_id: int | None = None) -> dict[str, int]:
    """Publish every message of ``path`` (optionally only ``topics``) into the current ROS domain.

    Parameters
    ----------
    path : path-like
        A recording: a bag directory (``eve``, ``run``, a sample in bags/) or an MCAP file.
    rate : float
        Speed factor on the recorded timing; 0 publishes as fast as possible.
    topics : list of str, optional
    wait_s : float
        Longest wait (s) for every topic to have a subscriber before the first message; publishing
        starts as soon as they all have one (or after ``wait_s`` without them).
    domain_id : int, optional
        ROS domain; default ROS_DOMAIN_ID of the environment.

    Returns
    -------
    dict
        Messages published per topic.
    """
    recording = Recording(path)
    types = recording.topics()
    unknown = [t for t in (topics or []) if t not in types]
    if unknown:
        raise ValueError(f"{path} has no topic {', '.join(unknown)}; it has: {', '.join(sorted(types))}")
    chosen = topics or sorted(types)
    ctx = init_context(domain_id=domain_id)
    stop = StopFlag()
    node = executor = None
    counts = {t: 0 for t in chosen}
    try:
        node = rclpy.create_node("qsdc_replay", context=ctx, **LIGHT_NODE)
        pubs = {t: node.create_publisher(message_class(types[t]), t, LOCKSTEP) for t in chosen}
        executor = make_executor(ctx, "single")
        executor.add_node(node)
        spin_until(executor, lambda: all(p.get_subscription_count() >= 1 for p in pubs.values()), wait_s, stop)
        messages = list(recording.iter(chosen))
        if not messages:
            return counts
        first = messages[0][1].log_time
        started = time.monotonic()
        for k, (topic, message) in enumerate(messages):
            if stop.stopped:
                break
            if rate > 0:
                due = started + (message.log_time - first) / 1e9 / rate
                delay = due - time.monotonic()
                if delay > 0:
                    time.sleep(delay)
            pubs[topic].publish(message.data)
            counts[topic] += 1
            if progress and (k % 1000 == 0 or k == len(messages) - 1):
                progress(k + 1, len(messages))
        # the last messages must reach every reader before the node goes: a reader behind on a loaded machine
        # would lose what its writer still held
        late = wait_for_acks(pubs.values(), ACK_WAIT_S)
        if late:
            node.get_logger().warning(f"not every reader acknowledged {', '.join(p.topic_name for p in late)} "
                                      f"within {ACK_WAIT_S:g} s; they may miss the last messages")
        return counts
    finally:
        shutdown(ctx, executor, node)
