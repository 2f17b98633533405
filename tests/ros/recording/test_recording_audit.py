"""The audit of a recording against what its writers published (qsdc_ros/ros/recording/audit.py), on synthetic
recordings: the steps a writer lists, the rules that say why a published step is missing, the lines that say it."""

from __future__ import annotations

import subprocess
import sys

import pytest

from qsdc_ros.ros.recording.audit import (
    DOWN,
    DROPPED,
    LATE,
    Held,
    Reports,
    StepRanges,
    audit,
    classify,
    step_topics,
    steps_key,
    windows,
)

S = 10**9  # ns per s: step k of the synthetic runs happens at k seconds
T, A = "/qsdc/channel/der1_to_der2", "/qsdc/plant/state"


def test_step_ranges_grow_by_one_range_end_in_order_and_stay_right_out_of_order():
    ascending = StepRanges()
    for k in range(100_000):
        ascending.add(k)
    assert ascending.ranges == [[0, 99_999]] and len(ascending) == 100_000
    r = StepRanges()
    for k in (5, 6, 0, 1, 9, 3, 2, 8, 7, 6, 20):
        r.add(k)
    assert r.text() == "0-3,5-9,20" and 4 not in r and 8 in r and len(r) == 10
    r.add(4)
    assert r.text() == "0-9,20"
    assert StepRanges.parse("0-199,250-399") == StepRanges([(250, 399), (0, 199)])
    assert StepRanges.parse("") == StepRanges() and StepRanges.parse("7").ranges == [[7, 7]]
    for bad in ("1-", "a", "3-1", "-2"):
        with pytest.raises(ValueError):
            StepRanges.parse(bad)
    everything = StepRanges.parse("0-399")
    assert everything.difference(StepRanges.parse("5-10,200-260,399")).text() == "0-4,11-199,261-398"
    assert StepRanges.parse("0-4").union(StepRanges.parse("5-9,12")).text() == "0-9,12"
    assert StepRanges.parse("0-99").text(", ", most=1) == "0-99" and \
        StepRanges.parse("0,2,4").text(", ", most=2) == "0, 2, ... (+1 more)"


def test_the_audit_imports_no_ros():
    code = "import sys, qsdc_ros.ros.recording.audit; print(any(m.startswith('rclpy') for m in sys.modules))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


def final(steps: str, life: str = "1") -> dict:
    return {"life": life, "final": "true", steps_key(T): steps}


def reports_of(**nodes) -> Reports:
    reports = Reports()
    for name, statuses in nodes.items():
        for values in statuses:
            reports.take(name, values)
    return reports


def recording(lives, closed_last=True) -> Held:
    """Lives of (A's steps, T's steps: {step: log time}): A logs every step it has at its second, T as given."""
    held = Held({})
    for index, (a_steps, t_steps) in enumerate(lives):
        held.new_life()
        for k in a_steps:
            held.add(A, k, k * S)
        for k, t in sorted(t_steps.items(), key=lambda kv: kv[1]):
            held.add(T, k, t)
        held.end_life(closed_last and index == len(lives) - 1)
    return held


def why(held: Held, published: str = "0-99", **nodes) -> dict:
    result = audit(held, reports_of(**(nodes or {"der1": [final(published)]})), {T: ("der1",)})
    return result.topics[T].missing


def test_a_recording_that_holds_what_was_published_lacks_nothing_and_says_so():
    held = recording([(range(100), {k: k * S + 1 for k in range(100)})])
    result = audit(held, reports_of(der1=[{"life": "1"}, final("0-99")]), {T: ("der1",)})
    assert result.lost == 0 and result.published == 100 and not result.unverified()
    assert result.summary() == "every published message recorded (100 on 1 topic)" and result.lines() == []


def test_a_step_missing_while_the_recorder_listened_was_dropped():
    # one life, closed cleanly: it listened from the start (readiness matched it before step 0) to the end
    held = recording([(range(100), {k: k * S + 1 for k in range(5, 98) if k != 50})])
    assert why(held) == {DROPPED: StepRanges.parse("0-4,50,98-99")}


def test_what_was_published_while_the_recorder_was_down_is_reader_down():
    # killed after step 39 (its last flush), back at 60 s with step 60: 40-59 were published while it had no life
    held = recording([(range(40), {k: k * S + 1 for k in range(40)}),
                      (range(60, 100), {k: k * S + 1 for k in range(60, 100)})])
    assert windows(held, T) == [(-float("inf"), 39, float("inf")), (60 * S + 1, float("inf"), float("inf"))]
    assert why(held) == {DOWN: StepRanges.parse("40-59")}
    # its last life killed too: what it would have got after its last flush is down time as well
    held = recording([(range(90), {k: k * S + 1 for k in range(90)})], closed_last=False)
    assert why(held) == {DOWN: StepRanges.parse("90-99")}


def test_what_a_restarted_recorder_got_no_history_of_was_reader_matched_late():
    # back at 60 s (the plant state of step 60), but it meets the link's writer only at 65 s: 60-64 came before
    held = recording([(range(40), {k: k * S + 1 for k in range(40)}),
                      (range(60, 100), {k: k * S + 1 for k in range(65, 100) if k != 80})])
    assert why(held) == {DOWN: StepRanges.parse("40-59"), LATE: StepRanges.parse("60-64"),
                         DROPPED: StepRanges.parse("80")}
    lines = audit(held, reports_of(der1=[final("0-99")]), {T: ("der1",)}).lines()
    assert lines == [f"{T}: 26 missing: steps 40-59 (reader down); steps 60-64 (reader matched late); steps 80 "
                     f"(dropped)"]
    # the writer hands a restarted reader part of its recent history at once, at its first packet: the holes in
    # that burst were published before it met the writer (down), not while it listened
    burst = {k: 65 * S for k in (61, 63)} | {k: k * S + 1 for k in range(65, 100)}
    held = recording([(range(40), {k: k * S + 1 for k in range(40)}), (range(60, 100), burst)])
    assert why(held) == {DOWN: StepRanges.parse("40-59"), LATE: StepRanges.parse("60,62,64")}


def test_steps_a_writer_never_published_are_not_missing():
    # a DER whose neighbour was disconnected from step 50 to 59 sent it nothing then, and lists what it sent
    held = recording([(range(100), {k: k * S + 1 for k in range(100) if not 50 <= k <= 59})])
    assert why(held, "0-49,60-99") == {}
    assert audit(held, reports_of(der1=[final("0-49,60-99")]), {T: ("der1",)}).published == 90
    assert why(held, "0-49,55-99") == {DROPPED: StepRanges.parse("55-59")}


def test_a_writer_without_a_final_status_leaves_its_topic_unverified():
    held = recording([(range(100), {k: k * S + 1 for k in range(100) if k != 30})])
    killed = audit(held, reports_of(der1=[{"life": "1", steps_key(T): "0-99"}]), {T: ("der1",)})
    assert killed.unverified() == [T] and killed.lost == 0 and killed.published == 0
    assert not killed.topics[T].checked
    assert killed.summary().startswith("not checked (1 topic): no final status listing the steps of der1 (a killed "
                                       "process")
    # a process killed and restarted: its first life's steps are not known, its second life's are checked
    again = audit(held, reports_of(der1=[{"life": "1"}, {"life": "2"}, final("20-99", life="2")]), {T: ("der1",)})
    assert again.unverified() == [T] and again.missing() == {T: 1} and again.topics[T].published == 80
    assert again.summary().startswith("1 of 80 published messages not recorded, on 1 of 1 topic (1 dropped); 1 "
                                      "topic not checked in full")
    # a writer never heard from at all
    assert audit(held, Reports(), {T: ("der1",)}).unverified() == [T]


def test_several_writers_of_a_topic_are_checked_together():
    # a forger's replays on the same link: a step counts as recorded if either writer's packet of it is held
    held = recording([(range(10), {k: k * S + 1 for k in range(10)})])
    reports = reports_of(der1=[final("0-9")], forger=[final("3-11")])
    result = audit(held, reports, {T: ("der1", "forger")})
    assert result.topics[T].missing == {DROPPED: StepRanges.parse("10-11")}


def test_a_missing_step_is_timed_by_the_steps_other_topics_hold():
    # back at 60 s, the link's writer met at 70 s: steps 60-69 are timed by the plant states after the restart
    # (late), 40-59, held on no topic, between steps 39 and 60 (down)
    held = recording([(range(40), {k: k * S + 1 for k in range(40)}),
                      (range(60, 100), {k: k * S + 1 for k in range(70, 100)})])
    missing = StepRanges.parse("40-69")
    assert classify(missing, held, T) == {DOWN: StepRanges.parse("40-59"), LATE: StepRanges.parse("60-69")}
    # timed by another recording (the chaos harness: both recorders), 40-59 happened after the restart
    when = ([0, 39, 40, 69, 70, 100], [0.0, 39.0 * S, 61.0 * S, 62.0 * S, 70.0 * S + 1, 100.0 * S])
    assert classify(missing, held, T, when) == {LATE: missing}


def test_the_topics_with_steps_and_their_writers_are_read_from_their_names():
    assert step_topics(["/qsdc/der3/measurement", "/qsdc/der3/command", "/clock", "/qsdc/plant/state",
                        "/qsdc/channel/der1_to_der2", "/qsdc/classical/der4_to_der5", "/diagnostics",
                        "/qsdc/alarms"]) == {
        "/qsdc/der3/measurement": ("measurement", ("plant",)), "/qsdc/der3/command": ("command", ("der3",)),
        "/clock": ("clock", ("plant",)), "/qsdc/plant/state": ("state", ("plant",)),
        "/qsdc/channel/der1_to_der2": ("link", ("der1",)), "/qsdc/classical/der4_to_der5": ("link", ("der4",))}


def test_a_recording_made_of_times_and_gaps_is_split_into_lives():
    held = Held.from_times({T: {k: k * S for k in list(range(10)) + list(range(20, 30))}}, gaps=[(9 * S, 20 * S)])
    assert [(life.start_ns, life.end_ns, life.closed) for life in held.lives] == [(0, 9 * S, False),
                                                                                  (20 * S, 29 * S, True)]
    assert [life.topics[T].steps.text() for life in held.lives] == ["0-9", "20-29"]


def test_topics_that_lack_the_same_steps_for_the_same_reasons_are_one_line():
    """After a recorder's down time every link lacks the same steps: one line for them all, not one per link; a
    topic that lacks something else keeps its own line, and past ``groups`` lines the rest are counted."""
    links = [f"/qsdc/channel/der{i}_to_der{i + 1}" for i in range(1, 6)]
    held = Held({})
    held.new_life()
    for k in range(100):
        for t in links:
            if not 40 <= k < 60 and not (t == links[4] and k == 80):
                held.add(t, k, k * S)
    held.end_life(True)
    result = audit(held, reports_of(**{f"der{i}": [{"life": "1", "final": "true", steps_key(t): "0-99"}]
                                        for i, t in enumerate(links, 1)}),
                   {t: (f"der{i}",) for i, t in enumerate(links, 1)})
    assert result.lines() == [
        f"4 topics ({links[0]}, {links[1]}, {links[2]} and 1 more): 20 missing each: steps 40-59 (dropped)",
        f"{links[4]}: 21 missing: steps 40-59, 80 (dropped)"]
    assert result.lines(groups=1) == [result.lines()[0], "... and 1 more topic lacking messages"]
