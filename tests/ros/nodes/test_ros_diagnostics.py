"""/diagnostics levels that mean something: a DER node fed bad packets, a silent neighbour, a forged tag.

DER 1 of three-node runs in this process (own Context and domain); the test
plays the plant and the neighbours and listens on /diagnostics. Each test waits
for the status it checks, with a generous deadline.
"""

from __future__ import annotations

import pytest
import rclpy
from diagnostic_msgs.msg import DiagnosticArray
from rclpy.executors import SingleThreadedExecutor

from qsdc_ros.plan import build_plan, topics
from qsdc_ros.ros.nodes.der_node import DerNode
from qsdc_ros.ros.nodes.diagnostics import ERROR, OK, WARN, level_of
from qsdc_ros.ros.nodes.runtime import init_context, spin_until
from qsdc_ros.ros.transport import codec
from qsdc_ros.ros.transport.qos import LOCKSTEP
from qsdc_ros.scenario import load_scenario

from der_harness import stand_in_for_der1_neighbours
from timing import deadline

pytestmark = pytest.mark.ros

DEADLINE_S = deadline(30.0)


@pytest.fixture
def der1(ros_domain, tmp_path):
    """A factory: DER 1 of a plan (``keystore``: with packet authentication), the stand-ins around it, and the
    /diagnostics statuses it publishes."""
    made = []

    def make(keystore=None):
        domain_id, _env = ros_domain
        ctx = init_context(domain_id=domain_id)
        der = DerNode(ctx, build_plan("three-node", "qsdc", eavesdropper=False, recorder=False, keystore=keystore),
                      "der1")
        driver = rclpy.create_node("test_driver", context=ctx)
        statuses = []
        driver.create_subscription(DiagnosticArray, topics.DIAGNOSTICS,
                                   lambda msg: statuses.extend(s for s in msg.status if s.name == "der1"), LOCKSTEP)
        pubs = stand_in_for_der1_neighbours(driver)
        executor = SingleThreadedExecutor(context=ctx)
        executor.add_node(der)
        executor.add_node(driver)
        made.append((ctx, executor, der, driver))
        assert spin_until(executor, lambda: der.ready and all(p.get_subscription_count() >= 1
                                                             for p in pubs.values()), DEADLINE_S)
        return der, pubs, statuses, executor

    yield make
    for ctx, executor, der, driver in made:
        executor.shutdown()
        der.destroy_node()
        driver.destroy_node()
        rclpy.shutdown(context=ctx)


def values(status) -> dict[str, str]:
    return {kv.key: kv.value for kv in status.values}


def wait_for_status(executor, statuses, accept, after=None):
    """The first status ``accept`` takes (published after status ``after``, if given), spinning until it comes
    (at most DEADLINE_S)."""
    def first():
        start = 0 if after is None else next(k for k, s in enumerate(statuses) if s is after) + 1
        return next((s for s in statuses[start:] if accept(s)), None)

    spin_until(executor, lambda: first() is not None, DEADLINE_S)
    found = first()
    assert found is not None, "no such status; the DER said: " + " | ".join(s.message for s in statuses[-5:])
    return found


def test_malformed_packets_and_a_silent_neighbour_make_the_der_warn_then_it_recovers(der1, three_node_step_zero):
    _der, pubs, statuses, executor = der1()
    first = wait_for_status(executor, statuses, lambda s: True)
    assert level_of(first) == OK and values(first)["steps_answered"] == "0"
    meas, pairs = three_node_step_zero.measurements[1], three_node_step_zero.pairs_to(1)
    pubs[2].publish(b"\x00\x01\x00\x00 not a channel packet")  # raw bytes on the link: undecodable
    pubs[2].publish(b"")
    pubs["meas"].publish(codec.encode_measurement(meas))
    pubs[2].publish(codec.encode_channel_packet(pairs[2], 2, 1, 0, 0.0))  # DER 3 stays silent
    warned = wait_for_status(executor, statuses, lambda s: level_of(s) == WARN and "3" in
                             values(s)["neighbours_missing"].split(","), after=first)
    v = values(warned)
    assert v["steps_answered"] == "1"  # it stepped without DER 3 after the neighbour timeout
    assert v["neighbours_missing"] == "3" and int(v["neighbour_steps_missed"]) == 1
    assert int(v["rejected_undecodable"]) == 2 == int(v["rejected_packets"])
    assert "stepped without DER(s) 3 (1x)" in warned.message or "rejected 2 packets (undecodable 2)" in \
        warned.message
    # a period with no new fault: back to OK, the totals kept
    recovered = wait_for_status(executor, statuses, lambda s: level_of(s) == OK, after=warned)
    assert values(recovered)["rejected_packets"] == "2" and values(recovered)["neighbours_missing"] == ""
    assert "2 packets rejected earlier" in recovered.message


def test_a_packet_failing_authentication_is_an_error(der1, tmp_path, three_node_step_zero):
    from qsdc_ros.security.keystore import Keystore

    path = tmp_path / "keys.yaml"
    Keystore.generate(load_scenario("three-node").communication_edges).save(path)
    _der, pubs, statuses, executor = der1(keystore=str(path))
    pair = three_node_step_zero.sent[2, 1]
    pubs[2].publish(codec.encode_channel_packet(pair, 2, 1, 0, 0.0))  # no tag: a forger's packet
    error = wait_for_status(executor, statuses, lambda s: level_of(s) == ERROR)
    assert values(error)["rejected_missing_tag"] == "1" and "missing_tag 1" in error.message
