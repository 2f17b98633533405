"""Property-based fuzzing of the channel receive path: nothing a link delivers crashes a DER.

Two generators, 6,000 packets each: arbitrary field values of a ChannelPacket,
and wire bytes of a valid packet with random bytes overwritten (most of which
no longer deserialize). Each packet is either accepted into the DER's inbox or
rejected with exactly one counted reason. Each test fuzzes its own DER, counts
its own cases (at least 5,000, so 10,000 between the two) and checks the defect
classes its generator reaches.
"""

from __future__ import annotations

from collections import Counter

import pytest
import rclpy
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from qsdc_msgs.msg import ChannelPacket
from rclpy.serialization import serialize_message

from qsdc_ros.control.signals import TwinPair
from qsdc_ros.plan import build_plan
from qsdc_ros.quantum.states import qubit_state
from qsdc_ros.ros.nodes.der_node import DerNode
from qsdc_ros.ros.nodes.runtime import init_context
from qsdc_ros.ros.transport import codec

pytestmark = [pytest.mark.ros, pytest.mark.slow]  # 6,000 packets a test
REASONS = {"size", "shape", "not_finite", "not_hermitian", "trace", "not_positive", "wrong_source",
           "wrong_destination", "stale_step", "future_step", "duplicate", "missing_tag", "bad_tag", "undecodable"}
FUZZ = settings(max_examples=6000, deadline=None, suppress_health_check=list(HealthCheck), derandomize=True)
#: packets each test must have fed (hypothesis may stop short of max_examples); 10,000 between the two tests
FLOOR = 5000


@pytest.fixture
def der():
    """A DER node of its own for one test (not spun: the test calls its link callbacks)."""
    from qsdc_ros.ros.launch.isolation import free_domain

    with free_domain() as domain_id:
        ctx = init_context(domain_id=domain_id)
        node = DerNode(ctx, build_plan("three-node", eavesdropper=False, recorder=False), "der2")
        try:
            yield node
        finally:
            node.destroy_node()
            rclpy.shutdown(context=ctx)


class Cases:
    """Feeds packets to a DER one at a time and tallies how each one ended."""

    def __init__(self, der):
        self.der = der
        self.outcomes = Counter()  # reason of each rejection, or "accepted"

    def feed(self, deliver) -> None:
        der = self.der
        before = Counter(der.rejected)
        inbox_before = sum(len(v) for v in der.inbox.values())
        deliver()  # must not raise
        new = der.rejected - before
        accepted = sum(len(v) for v in der.inbox.values()) - inbox_before
        assert (sum(new.values()), accepted) in ((1, 0), (0, 1)), (dict(new), accepted)
        assert set(der.rejected) <= REASONS
        self.outcomes.update(new if new else {"accepted": 1})
        der.inbox.clear()  # keep every packet a fresh case

    @property
    def count(self) -> int:
        return sum(self.outcomes.values())


floats = st.floats(allow_nan=True, allow_infinity=True, width=64) | st.sampled_from([0.0, 0.5, -0.5, 1.0, 1e308])
entries = st.lists(floats, min_size=4, max_size=4) | st.lists(floats, max_size=9)
matrices = st.builds(lambda dim, re, im: (dim, re, im), st.just(2) | st.integers(0, 2 ** 32 - 1), entries, entries)


def test_arbitrary_field_values_never_crash_a_der(der):
    cases = Cases(der)

    @FUZZ
    @given(step=st.integers(0, 2 ** 64 - 1), source=st.just(1) | st.integers(0, 2 ** 16 - 1),
           dest=st.just(2) | st.integers(0, 2 ** 16 - 1),
           first=matrices, second=matrices, tag=st.binary(max_size=40))
    def case(step, source, dest, first, second, tag):
        msg = ChannelPacket(step=step, source_der=source, destination_der=dest, auth_tag=list(tag))
        for twin, (dim, re, im) in ((msg.first_twin, first), (msg.second_twin, second)):
            twin.dim, twin.real, twin.imag = dim, re, im
        cases.feed(lambda: der.on_link(1, msg))

    case()
    assert cases.count >= FLOOR, dict(cases.outcomes)
    # every defect class a field can carry was generated, and rejected for that reason
    expected = {"not_finite", "size", "not_hermitian", "trace", "wrong_source", "wrong_destination"}
    assert expected <= set(cases.outcomes), dict(cases.outcomes)


_rho = qubit_state(1.0, 0.4)
VALID = serialize_message(codec.encode_channel_packet(TwinPair(_rho, _rho), 1, 2, 3, 0.03))


def test_corrupted_wire_bytes_never_crash_a_der(der):
    cases = Cases(der)

    @FUZZ
    @given(edits=st.lists(st.tuples(st.integers(0, len(VALID) - 1), st.integers(0, 255)), min_size=1, max_size=6),
           cut=st.integers(0, len(VALID)))
    def case(edits, cut):
        data = bytearray(VALID)
        for index, value in edits:
            data[index] = value
        cases.feed(lambda: der.on_link_bytes(1, bytes(data[: max(cut, 4)])))

    case()
    assert cases.count >= FLOOR, dict(cases.outcomes)
    # bytes that no longer deserialize, bytes that still make a valid packet, and bytes that deserialize into a
    # packet with a broken field
    assert {"undecodable", "accepted"} <= set(cases.outcomes), dict(cases.outcomes)
    assert set(cases.outcomes) - {"undecodable", "accepted"}, dict(cases.outcomes)
