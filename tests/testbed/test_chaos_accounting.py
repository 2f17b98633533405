"""The chaos run's packet accounting: which published packets the eavesdropper's bag must hold, and whether a
missing one was lost while she was down or otherwise (built on synthetic recordings, no ROS)."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from qsdc_ros.plan import build_plan, topics
from testbed.chaos import link_accounting, listening, packet_accounting, published_steps, step_times

S = 10**9  # ns per s: step k of the synthetic runs happens at k seconds


class FakeRecording:
    """What :func:`packet_accounting` reads of a Recording: topics, decoded messages with log times, gaps."""

    def __init__(self, messages, gaps=()):
        self.messages, self.gaps = messages, list(gaps)  # (topic, msg, log time ns)

    def topics(self):
        return sorted({t for t, _, _ in self.messages})

    def decoded(self, names=None, log_time=False):
        for topic, msg, t in sorted(self.messages, key=lambda m: m[2]):
            if names is None or topic in names:
                yield (topic, msg, t) if log_time else (topic, msg)


def packet(step):
    return SimpleNamespace(step=step)


def status(name, **values):
    kvs = [SimpleNamespace(key=k, value=str(v)) for k, v in values.items()]
    return SimpleNamespace(status=[SimpleNamespace(name=name, values=kvs)])


def test_a_packet_missing_while_she_listened_is_lost_otherwise():
    held = {k: k * S for k in range(100) if k != 50}
    one = link_accounting(np.arange(100), held, step_times({"l": held}), [])
    assert (one["published"], one["recorded"], one["lost_while_down"], one["lost_otherwise"]) == (100, 99, 0, 1)
    assert one["lost_otherwise_steps"] == [50]


def test_what_her_down_time_and_her_rejoin_cost_is_lost_while_down_and_a_later_loss_is_not():
    # she dies after logging step 39 (at 39 s) and is back at 60 s: the writer hands her steps 55, 56 and 58
    # at once then (57 lost on the way: published before she was matched), then the rest as it goes, but 80
    clock = {k: k * S + 1 for k in range(100)}  # another topic timing every step (the run recorder's states)
    held = {k: k * S + 2 for k in range(40)}
    held.update({k: 60 * S for k in (55, 56, 58)})
    held.update({k: k * S + 2 for k in range(60, 100) if k != 80})
    gaps = [(39 * S + 2, 60 * S)]
    assert listening(held, gaps) == [(-np.inf, 39.0), (60.0 * S, np.inf)]
    one = link_accounting(np.arange(100), held, step_times({"l": held, "state": clock}), gaps)
    assert one["lost_while_down"] == len(range(40, 55)) + 2  # 40-54, 57 and 59 (59 happened before 60 s)
    assert one["lost_otherwise"] == 1 and one["lost_otherwise_steps"] == [80]


def test_a_step_handed_over_late_is_timed_by_the_steps_after_it():
    # nothing times step 5 but a burst that delivered it at 9 s, after step 6 was logged at 6 s
    keys, times = step_times({"a": {4: 4 * S, 5: 9 * S, 6: 6 * S}})
    assert list(keys) == [4, 5, 6] and list(times) == [4 * S, 6 * S, 6 * S]


def test_the_plant_proves_a_packet_where_its_writer_answered_and_its_reader_was_connected():
    columns = {"connected_2": np.array([1, 1, 0, 1, 1, 1.0])}
    nan = np.nan
    telemetry = {"step": np.array([0, 1, 2, 3, 5]), "phase_1": np.array([0.1, nan, 0.3, 0.4, 0.5])}
    assert list(published_steps(columns, telemetry, 1, 2)) == [0, 3, 5]  # 1: no answer; 2: reader out; 4: none
    assert list(published_steps(columns, telemetry, 1, 2, skip_steps=[3, 99])) == [0, 5]


@pytest.fixture
def three_node():
    return build_plan("three-node", "qsdc")


def _run(plan, drop=(), said=None, steps=50, partitions=()):
    links = [t for t in plan.reads("eavesdropper") if t.kind == "link"]
    eve = FakeRecording([(t.name, packet(k), k * S + 5) for t in links for k in range(steps)
                         if (t.name, k) not in drop])
    diagnostics = [("/diagnostics", status(plan.ders()[t.link.source], **{
        f"published_to_der{t.link.destination}": (said or {}).get(t.name, steps)}), steps * S) for t in links]
    rec = FakeRecording([(topics.PLANT_STATE, packet(k), k * S) for k in range(steps)] + diagnostics)
    columns = {f"connected_{i}": np.ones(steps) for i in plan.ders()}
    telemetry = {"step": np.arange(steps), **{f"phase_{i}": np.zeros(steps) for i in plan.ders()}}
    return packet_accounting(plan, eve, rec, columns, telemetry, partitions=partitions)


def test_the_accounting_of_a_run_counts_every_link(three_node):
    clean = _run(three_node)
    assert (clean["published"], clean["recorded"], clean["lost_otherwise"]) == (300, 300, 0)
    assert clean["published_reported"] == 300 and not clean["reported_exceeds"]
    lossy = _run(three_node, drop={("/qsdc/channel/der2_to_der3", 20), ("/qsdc/channel/der3_to_der1", 7)})
    assert (lossy["recorded"], lossy["lost_otherwise"], lossy["lost_while_eve_down"]) == (298, 2, 0)
    assert any(w.startswith("/qsdc/channel/der2_to_der3: 1 lost") and w.endswith("steps 20")
               for w in lossy["lost_otherwise_where"])


def test_a_writer_that_says_it_sent_more_than_the_records_show_is_named(three_node):
    out = _run(three_node, said={"/qsdc/channel/der1_to_der2": 52})  # one more than one per life: unexplained
    assert out["reported_exceeds"] == ["/qsdc/channel/der1_to_der2: its writer says 52, the records show 50"]
    assert not _run(three_node, said={"/qsdc/channel/der1_to_der2": 51})["reported_exceeds"]


def test_what_a_partition_between_her_and_the_writer_cost_is_lost_while_cut_off():
    # her host cut off from the writer's from 70 s to 76 s: steps 70-75 never reach her; she has the rest
    clock = {k: k * S + 1 for k in range(100)}
    held = {k: k * S + 2 for k in range(100) if not 70 <= k <= 75}
    when = step_times({"l": held, "state": clock})
    alone = link_accounting(np.arange(100), held, when, [])
    assert alone["lost_otherwise"] == 6 and alone["lost_while_cut_off"] == 0
    cut = link_accounting(np.arange(100), held, when, [], cut=[(70 * S, 76 * S)])
    assert (cut["lost_while_down"], cut["lost_while_cut_off"], cut["lost_otherwise"]) == (0, 6, 0)


def test_a_partition_of_a_third_host_cuts_nobody_off():
    plan = build_plan("three-node", "qsdc", hosts=["A=plant,recorder", "B=der1-2", "C=der3,eavesdropper"])
    drop = {("/qsdc/channel/der1_to_der2", k) for k in range(20, 26)}
    assert _run(plan, drop=drop, partitions=[("A", 20 * S, 26 * S)])["lost_otherwise"] == 6
    cut = _run(plan, drop=drop, partitions=[("C", 20 * S, 26 * S)])  # her host: der1 > der2 is B's, cut off
    assert (cut["lost_otherwise"], cut["lost_while_eve_cut_off"]) == (0, 6)


def test_what_was_on_its_way_when_its_writer_was_killed_died_with_it():
    clock = {k: k * S + 1 for k in range(100)}
    held = {k: k * S + 2 for k in range(100) if k not in (40, 41, 80)}  # 40, 41 as its writer died; 80 not
    one = link_accounting(np.arange(100), held, step_times({"l": held, "state": clock}), [], killed=[41 * S])
    assert (one["lost_with_writer"], one["lost_otherwise"], one["lost_otherwise_steps"]) == (2, 1, [80])


def test_only_published_packets_count_as_lost_and_each_is_named_with_its_reason():
    # her down time from 39 s to 60 s, but the writer published nothing at steps 45-59 (its reader DER was out):
    # only 40-44 were lost while she was down; she met the writer again at 62 s, so 60-61 came before (late)
    clock = {k: k * S + 1 for k in range(100)}
    published = [k for k in range(100) if not 45 <= k <= 59]
    held = {k: k * S + 2 for k in range(40)} | {k: k * S + 2 for k in range(62, 100) if k != 90}
    gaps = [(39 * S + 2, 60 * S + 1)]
    one = link_accounting(published, held, step_times({"l": held, "state": clock}), gaps)
    assert one["published"] == 85 and one["recorded"] == 77
    assert (one["lost_while_down"], one["lost_matched_late"], one["lost_otherwise"]) == (7, 2, 1)
    assert one["missing"] == {"reader down": "40-44", "reader matched late": "60-61", "dropped": "90"}
