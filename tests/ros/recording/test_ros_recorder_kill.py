"""The real recorders of a composed ac-step-load run SIGKILLed mid-run and restarted: each bag gets a second file,
the first one readable up to its last flush, and what is missing is exactly what was published while they were
down, as their audits, ``qsdc health``, ``qsdc plot`` and ``qsdc attack`` say."""

from __future__ import annotations

import re
import time
import warnings

import numpy as np
import pytest

from qsdc_ros.cli import main
from qsdc_ros.engine.result import read_columns_csv
from qsdc_ros.plan import build_plan, topics
from qsdc_ros.ros.recording.audit import DOWN, LATE, StepRanges
from qsdc_ros.ros.recording.bag_dir import read_metadata
from qsdc_ros.ros.recording.errors import IncompleteRecording
from qsdc_ros.ros.recording.mcap_reader import Recording
from qsdc_ros.ros.tools.gaps import missing_ranges

from helpers import wait_for
from plant_watcher import watched_run
from timing import deadline

pytestmark = [pytest.mark.ros, pytest.mark.slow, pytest.mark.heavy]
#: generous deadlines for a loaded 2-core machine; each wait ends at its event
EVENT_S = 180.0
#: the recorders' flush period (s): a SIGKILL loses at most what came since the last flush
FLUSH_S = 1.0
#: how long before the kill the first lost state may have been published: a flush period, a status period, a
#: margin, and the backlog the recorder itself last reported in the killed file (what it had received but not yet
#: written: its lag behind its input, which a loaded machine makes seconds; see :func:`reported_backlog_s`)
LAG_S = FLUSH_S + 1.0 + 2.0
#: how late the test's own subscriber may receive a state after it was published (its executor shares a loaded
#: machine with the run: seen 12 and 23 ms after a kill), on the reference host
WITNESS_LAG_S = deadline(0.5)


def reported_backlog_s(rec: Recording, node: str = "recorder") -> float:
    """The largest backlog (s) ``node`` reported on /diagnostics in ``rec`` (0 if it reported none)."""
    backlog = [float(kv.value) for _t, msg in rec.decoded([topics.DIAGNOSTICS]) for st in msg.status
               if st.name == node for kv in st.values if kv.key == "backlog_s"]
    return max(backlog, default=0.0)


def union(why: dict) -> StepRanges:
    """The steps of every reason of an audit's entry (reason -> StepRanges), together."""
    out = StepRanges()
    for steps in why.values():
        out = out.union(steps)
    return out


def flushed_count(bag, index: int) -> int:
    """Messages the bag's metadata counts in its file ``index`` (0 before it is listed)."""
    try:
        files = read_metadata(bag).get("files") or []
    except Exception:
        return 0
    return int(files[index]["message_count"]) if len(files) > index else 0


def held(bag, index: int) -> Recording | None:
    """What file ``index`` of ``bag`` holds so far (up to its last flush), None before it is there."""
    if not flushed_count(bag, index):
        return None
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", IncompleteRecording)
        return Recording(bag / f"{bag.name}_{index}.mcap")


def states_in(bag) -> int:
    """Plant states the second file of run recorder's ``bag`` holds so far."""
    rec = held(bag, 1)
    return rec.count(topics.PLANT_STATE) if rec else 0


def topics_in(bag, index: int) -> int:
    """Topics of which file ``index`` of ``bag`` holds a message so far."""
    rec = held(bag, index)
    return len({c.topic for c, _ in rec.messages}) if rec else 0


def test_recorders_killed_and_restarted_lose_exactly_their_down_time(tmp_path, capsys):
    out = tmp_path / "run"
    plan = build_plan("ac-step-load", "qsdc", {"t_end": "600"}, ders_per_process=5)  # stopped by the test
    with watched_run(plan, out) as (run, watcher):
        # the test's own subscriber, a witness of when the plant published each state, matched for 100 of them
        wait_for("the test's subscriber receiving the plant's states", lambda: len(watcher.seen) >= 100, EVENT_S)
        wait_for("both bags flushed once", lambda: flushed_count(out / "run", 0) and flushed_count(out / "eve", 0),
                 EVENT_S)
        kill_sent_ns = time.time_ns()
        run.kill("recorder")  # returns once the process is gone
        killed_ns = time.time_ns()
        run.kill("eavesdropper")
        step_killed = watcher.latest["step"]
        watcher.wait_for("the plant going on without its recorders", lambda r: r["step"] >= step_killed + 50, EVENT_S)
        restarted_ns = time.time_ns()
        run.restart("recorder")
        run.restart("eavesdropper")
        wait_for("the restarted recorder holding plant states in its second file", lambda: states_in(out / "run"),
                 EVENT_S)
        writing_ns = time.time_ns()
        # each writer meets the restarted readers at its own time: every link's down time ends when she has it
        wait_for("the restarted eavesdropper holding every link in her second file",
                 lambda: topics_in(out / "eve", 1) >= 40, EVENT_S)
        step_back = watcher.latest["step"]
        watcher.wait_for("the run going on, recorded", lambda r: r["step"] >= step_back + 50, EVENT_S)
    # the run as the plant had it: every step from 0 to where it was stopped
    truth = read_columns_csv(out / "trajectories.csv")
    last = round(truth["t"][-1] / 0.01)
    assert len(truth["t"]) == last + 1

    with pytest.warns(IncompleteRecording):
        rec = Recording(out / "run")
    assert [f.name for f in rec.files] == ["run_0.mcap", "run_1.mcap"]
    # the killed file finished by the restarted recorder after its last flush, and marked so
    assert not rec.complete and any("run_0.mcap: incomplete: its writer was killed" in p
                                    for p in rec.problems), rec.problems
    assert len(rec.gaps) == 1
    end, start = rec.gaps[0]
    # the bag lacks the time from its last flush before the kill to its first message after the restart
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", IncompleteRecording)
        lag_s = LAG_S + reported_backlog_s(Recording(out / "run" / "run_0.mcap"))
    assert kill_sent_ns - lag_s * 1e9 <= end <= killed_ns and start >= restarted_ns
    states = {int(m.step): (np.array(m.values), t) for _, m, t in rec.decoded([topics.PLANT_STATE], log_time=True)}
    # one run of missing steps, and exactly those the plant published while the recorder had nothing: the test's
    # own subscriber received each of them between the two files' ends (within its delivery jitter)
    (first, lost_last), = missing_ranges(states)
    before, after = states[first - 1][1], states[lost_last + 1][1]  # the topic's last state before, first after
    assert before <= end and after >= start
    # the down time, as the test's own subscriber saw the plant publish: the missing run begins at most a flush (and
    # the recorder's lag) before the kill was sent and before the killed process was gone (as the witness, a little
    # late, saw it), and every state in it was published before the restarted recorder had its first state. It may
    # end before the restart: the plant's reliable writer can still deliver to the restarted reader what the killed
    # one never acknowledged (seen on some runs); what it does not deliver is the run.
    seen = watcher.seen
    assert kill_sent_ns - lag_s * 1e9 <= seen[first] <= killed_ns + WITNESS_LAG_S * 1e9, (seen[first] - killed_ns) / 1e9
    assert seen[lost_last] <= writing_ns
    assert max(states) >= lost_last + 50
    names = next(iter(rec.decoded([topics.PLANT_STATE])))[1].names
    for step, (values, _) in states.items():  # what the bag holds is what the plant had, bit for bit
        if step <= last:
            np.testing.assert_array_equal(values, [truth[n][step] for n in names], err_msg=f"step {step}")

    # rosbags opens both bags: every file, the killed one up to its last flush
    from rosbags.rosbag2 import Reader

    for bag in ("run", "eve"):
        with Reader(out / bag) as reader:
            assert sum(1 for _ in reader.messages()) == read_metadata(out / bag)["message_count"] > 0

    with pytest.warns(IncompleteRecording):
        eve = Recording(out / "eve")
    assert len(eve.gaps) == 1 and [f.name for f in eve.files] == ["eve_0.mcap", "eve_1.mcap"]
    # each link lacks at most one run of steps, inside her down time (a writer may still hold some of what she
    # missed in its history and deliver it once she is back), and her audit (the DERs' final counts against the
    # bag's files) counts exactly those
    logged = {}
    for topic, msg, t in eve.decoded(log_time=True):
        logged.setdefault(topic, {})[int(msg.step)] = t
    lost = {topic: missing_ranges(steps) for topic, steps in logged.items()}
    assert all(len(r) <= 1 for r in lost.values()) and any(lost.values()), lost
    eve_end, eve_start = eve.gaps[0]
    assert all(logged[t][a - 1] <= eve_end and logged[t][b + 1] >= eve_start for t, r in lost.items() for a, b in r)
    assert eve.missing == {t: b - a + 1 for t, r in lost.items() for a, b in r}

    # each restarted recorder's audit (its bag's qsdc_audit record, from every file of it against the writers'
    # final statuses): exactly those runs of steps are missing, published while it was down or before it met their
    # writer again, none while it listened
    assert set(rec.missing_steps[topics.PLANT_STATE]) <= {DOWN, LATE}
    assert union(rec.missing_steps[topics.PLANT_STATE]) == StepRanges([(first, lost_last)])
    assert eve.missing_steps and all(set(why) <= {DOWN, LATE} for why in eve.missing_steps.values())
    assert {t: union(why) for t, why in eve.missing_steps.items()} == \
        {t: StepRanges(r) for t, r in lost.items() if r}
    assert rec.missing and not rec.unverified and not eve.unverified

    # qsdc health says the same, counted from the bags read back: per bag how many, then per topic which and why
    capsys.readouterr()
    assert main(["health", str(out)]) == 0  # nothing dropped: the exit status is the nodes'
    said = capsys.readouterr().out
    lost_states = union(rec.missing_steps[topics.PLANT_STATE])
    assert re.search(rf"^run: {sum(rec.missing.values())} of \d+ published messages not recorded, on "
                     rf"{len(rec.missing)} of \d+ topics \(\d+ reader down", said, re.M), said
    assert re.search(rf"^eve: {sum(eve.missing.values())} of \d+ published messages not recorded", said, re.M), said
    # the plant state's line, alone or in the line of the topics that lack the same steps for the same reasons
    assert re.search(rf"^  ({re.escape(topics.PLANT_STATE)}|\d+ topics \(.*\)): {len(lost_states)} missing"
                     rf"( each)?: steps .*\(reader down\)", said, re.M), said
    assert "(dropped)" not in said

    capsys.readouterr()
    assert main(["plot", str(out / "run"), "--out", str(tmp_path / "plot")]) == 0
    said = capsys.readouterr().out
    lines = [line for line in said.splitlines() if line.startswith("missing: ")]
    assert len(lines) == 1 and f"steps {first}-{lost_last} of 1 plant state topic not recorded" in lines[0], said
    assert f"recorded: {sum(rec.missing.values())} of " in said and "; qsdc health says which steps, and why" in said
    assert re.search(r"down from \S+ to \S+ \((\d+\.\d+) s\)", lines[0]).group(1) == f"{(start - end) / 1e9:.3f}"
    plotted = read_columns_csv(tmp_path / "plot" / "trajectories.csv")
    assert len(plotted["t"]) == len(states)

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", IncompleteRecording)
        assert main(["attack", str(out / "eve"), "--out", str(tmp_path / "attack"), "--copies", "200"]) == 0
    said = capsys.readouterr().out
    (line,) = [line for line in said.splitlines() if line.startswith("note: missing:")]
    assert f"of {len(eve.missing)} link topic" in line and f"({(eve_start - eve_end) / 1e9:.3f} s)" in line, said
