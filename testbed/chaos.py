"""``qsdc chaos PLAN``: a run plan across its hosts (network namespaces) under a seeded schedule of faults.

The hosts are built as the hosts tests build them (:class:`testbed.netns.TestNetwork`, addresses in
198.18.0.0/15; every host but the plant's is wired through a relay, so its link can be shaped), each runs
``qsdc host --control FILE`` and the schedule is carried out in wall time from the moment the lockstep is
under way:

* ``der_kill``: a process of DERs SIGKILLed, restarted after its down time (its DERs rejoin);
* ``host_kill``: every process of one host without the plant SIGKILLed, all restarted together;
* ``partition``: one host without the plant cut off from the switch (3-20 s);
* ``loss``: a loss burst (1-10 % of the frames, both ways) on one host's link;
* ``delay``: a delay step (5-50 ms one way) on one host's link;
* ``eve_kill``, ``recorder_kill``: the eavesdropper's or the run recorder's process SIGKILLed and restarted;
  each restart adds the next file to the same bag directory (``eve/eve_1.mcap``, ...).

The plant is never killed. Faults overlap at random (never two of the same kind on the same target at
once, nor a kill of a process that is already down). The schedule is a pure function of the plan, the
duration and the seed (:func:`make_schedule`), printed before the run. At the end the invariants of
:func:`check` are each a line of the report and a field of its JSON.
"""

from __future__ import annotations

import contextlib
import json
import os
import random
import subprocess
import sys
import time
from dataclasses import asdict, dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

from qsdc_ros.ros.recording.audit import DOWN, DROPPED, LATE, Held, StepRanges, classify, windows
from testbed.netns import LinkShape, TestNetwork, ros_env

#: the kinds of faults, in the order the report lists them
KINDS = ("der_kill", "host_kill", "partition", "loss", "delay", "eve_kill", "recorder_kill")
#: (shortest, longest) down time or duration of each kind (s)
LENGTH_S = {"der_kill": (2.0, 8.0), "host_kill": (3.0, 10.0), "partition": (3.0, 20.0), "loss": (3.0, 15.0),
            "delay": (3.0, 15.0), "eve_kill": (2.0, 8.0), "recorder_kill": (2.0, 8.0)}
#: how long (s) a restarted process lives before it may be killed again
LIFE_S = 15.0
#: the frequency every DER is back within (Hz) after the faults, and how long that may take (s of wall time)
F_NOMINAL, F_TOLERANCE, RESTORE_LIMIT_S = 60.0, 0.01, 60.0
#: a process's warm-up (s after its start): imports, discovery, the first steps, and its DDS histories and malloc
#: arenas taking their size with the first faults. The memory invariant measures each life of a process from the end
#: of its own warm-up to its end
RSS_WARMUP_S = 120.0
#: how much a process's resident memory may grow after its warm-up (MB)
RSS_LIMIT_MB = 5.0
#: a life is measured when it lived at least this long after its warm-up (s): a shorter one shows no trend
RSS_WINDOW_MIN_S = 60.0
#: a process's "start" memory for the figure of growth from the start: its first sample once it has run this long
#: (s; imports and discovery done)
RSS_SETTLE_S = 30.0
#: the period (s) of the resident memory series of every life (the report's, the soak benchmark's plot)
RSS_EVERY_S = 10.0
#: what a writer had on its way to the eavesdropper when a partition cut her off (s): a frame lost just before
#: it is resent after a heartbeat (20 ms) and a NACK, a round trip over a relay with up to 50 ms of delay
CUT_SLACK_S = 1.0
#: lockstep timeouts of a chaos run: the plant's silence a host without it rides through is five answer
#: timeouts (RosRun.peer_silence_limit), longer than the longest partition
TIMEOUT_S = 5.0


@dataclass(frozen=True)
class Fault:
    """One fault of a schedule: what, on which process or host, from when (s after the lockstep began), for
    how long (s), and how much (a loss fraction, a delay in ms; None for kills and partitions)."""

    kind: str
    target: str
    start_s: float
    length_s: float
    value: float | None = None

    @property
    def end_s(self) -> float:
        return self.start_s + self.length_s

    def text(self) -> str:
        how = "" if self.value is None else (f" {self.value * 100:.1f} % loss" if self.kind == "loss"
                                             else f" +{self.value:.0f} ms")
        return (f"{self.start_s:7.1f} s - {self.end_s:7.1f} s  {self.kind:<13} {self.target}{how}")


def _targets(plan) -> dict[str, list[str]]:
    """What each kind of fault may hit in ``plan``."""
    plant_host = plan.host_of(plan.plant.name)
    ders = [p.name for p in plan.processes.values() if all(plan.node(n).role == "der" for n in p.nodes)]
    hosts = [h for h in plan.hosts if h != plant_host]
    roles = {n: plan.node(n).role for p in plan.processes.values() for n in p.nodes}
    eve = [p.name for p in plan.processes.values() if all(roles[n] == "eavesdropper" for n in p.nodes)]
    recorder = [p.name for p in plan.processes.values() if all(roles[n] == "recorder" for n in p.nodes)]
    return {"der_kill": ders, "host_kill": hosts, "partition": hosts, "loss": hosts, "delay": hosts,
            "eve_kill": eve, "recorder_kill": recorder}


def processes_hit(plan, fault: Fault) -> set[str]:
    """The processes a kill takes down (none for a network fault)."""
    if fault.kind == "host_kill":
        return {p.name for p in plan.processes_on(fault.target)}
    return {fault.target} if fault.kind.endswith("_kill") else set()


def make_schedule(plan, duration_s: float, seed: int, lead_in_s: float | None = None,
                  tail_s: float | None = None, kinds=None) -> list[Fault]:
    """A seeded schedule of overlapping faults for ``plan`` over ``duration_s`` seconds.

    Faults start between ``lead_in_s`` (default 5 % of the duration, at least 3 s) and end before
    ``duration_s - tail_s`` (default a quarter of the duration, at least 15 s: the DERs rejoin and the
    frequency settles before the run ends). About one fault starts every 4 s (at least ten, and every kind
    the plan has a target for, at least once); none overlaps another of its kind on its target, and no kill
    hits a process that is down already. ``kinds`` (default :data:`KINDS`) restricts the schedule to those kinds
    of faults (a shorter reproduction of what one kind does).

    Returns
    -------
    list of Fault
        Sorted by start time.
    """
    rng = random.Random(seed)
    lead_in = max(3.0, 0.05 * duration_s) if lead_in_s is None else lead_in_s
    tail = max(15.0, 0.25 * duration_s) if tail_s is None else tail_s
    window = duration_s - tail - lead_in
    if window < 10.0:
        raise ValueError(f"a chaos run of {duration_s:g} s leaves {window:.0f} s for faults; give at least "
                         f"{10.0 + lead_in + tail:.0f} s")
    targets = _targets(plan)
    unknown = sorted(set(kinds or ()) - set(KINDS))
    if unknown:
        raise ValueError(f"no fault kind {', '.join(unknown)} (the kinds: {', '.join(KINDS)})")
    kinds = [k for k in KINDS if targets[k] and (kinds is None or k in kinds)]
    if not kinds:
        raise ValueError("the plan has no target for any of the fault kinds asked for")
    wanted = max(10, int(window / 4.0))
    order = rng.sample(kinds, len(kinds)) + [rng.choice(kinds) for _ in range(wanted - len(kinds))]
    faults: list[Fault] = []
    for kind in order:
        for _attempt in range(50):
            low, high = LENGTH_S[kind]
            length = round(rng.uniform(low, min(high, window / 2)), 1)
            start = round(lead_in + rng.uniform(0.0, window - length), 1)
            target = rng.choice(targets[kind])
            value = None
            if kind == "loss":
                value = round(rng.uniform(0.01, 0.10), 3)
            elif kind == "delay":
                value = round(rng.uniform(5.0, 50.0), 1)
            fault = Fault(kind, target, start, length, value)
            hit = processes_hit(plan, fault)
            # a process restarted lives LIFE_S before it is killed again (a restarted recorder must match its
            # writers and record before it is taken down once more); other faults only never share a target
            # with one of their kind at once
            clash = any(
                (hit & processes_hit(plan, f)
                 and f.start_s < fault.end_s + LIFE_S and fault.start_s < f.end_s + LIFE_S)
                or (f.kind == kind and f.target == target and f.start_s < fault.end_s and fault.start_s < f.end_s)
                for f in faults)
            if not clash:
                faults.append(fault)
                break
    return sorted(faults, key=lambda f: (f.start_s, f.kind, f.target))


def overlapping(faults: list[Fault]) -> int:
    """How many faults overlap at least one other in time."""
    return sum(1 for f in faults if any(g is not f and g.start_s < f.end_s and f.start_s < g.end_s
                                        for g in faults))


# --- the run ---------------------------------------------------------------------------------------------
def chaos_plan(plan, duration_s: float, domain_id: int):
    """``plan`` as a chaos run runs it: ``duration_s`` of simulated time in real time (the lockstep paced at
    ``dt``, so the schedule's wall times are the run's), the lockstep timeouts of :data:`TIMEOUT_S`, the domain
    ``domain_id``."""
    lockstep = replace(plan.lockstep, realtime=True, timeout=max(plan.lockstep.timeout, TIMEOUT_S),
                       neighbour_timeout=max(plan.lockstep.neighbour_timeout, TIMEOUT_S / 2))
    plan = replace(plan, settings={**plan.settings, "t_end": f"{duration_s:g}"}, lockstep=lockstep)
    return plan.with_ros(domain_id=domain_id)


def _rss_mb(pid: int) -> float | None:
    try:
        for line in Path(f"/proc/{pid}/status").read_text().splitlines():
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024.0
    except (OSError, ValueError, IndexError):
        return None
    return None


def _pids(logs: Path) -> list[tuple[str, str, int]]:
    """(host, process, pid) of every process the hosts' launchers started, in order."""
    out = []
    for path in sorted(logs.glob("pids-*.txt")):
        host = path.stem.removeprefix("pids-")
        for line in path.read_text().splitlines():
            name, _, pid = line.partition(" ")
            if pid.strip().isdigit():
                out.append((host, name, int(pid)))
    return out


class Memory:
    """Resident memory of every life of every process of the run (a process restarted is a new life), sampled:
    each life's series every :data:`RSS_EVERY_S`, its first sample once settled (:data:`RSS_SETTLE_S`), its first
    once warmed up (:data:`RSS_WARMUP_S`) and its last before the plant's last step (then the plant writes its
    outputs and plots, and the others drain and close: not the run's steady state) or before it died.

    What a process takes to start and to meet its peers, and what Fast DDS takes for its histories with the first
    faults, is its warm-up; a leak keeps growing after it (:meth:`window_changes`: from the end of the warm-up to
    the end). A process restarted during the run has a warm-up of its own, counted from its own start: it imports,
    discovers and fills its histories anew, as the others did at the start of the run.

    Parameters
    ----------
    logs : pathlib.Path
        The run's ``logs/`` (the launchers' ``pids-<host>.txt``).
    plant_output : pathlib.Path
        What the plant's host prints (its progress; ``step N/N (100%)`` after the last step).
    """

    def __init__(self, logs: Path, plant_output: Path):
        self.logs, self.plant_output = logs, plant_output
        self.started = time.monotonic()
        self.frozen = False
        self.order: list[int] = []  # pids in the order they were first seen
        self.life: dict[int, dict] = {}  # pid -> its record (see lives())

    def sample(self) -> None:
        if self.frozen:
            return
        with contextlib.suppress(OSError):
            self.frozen = "(100%)" in self.plant_output.read_text(errors="replace")
        if self.frozen:
            return
        now = time.monotonic()
        for host, name, pid in _pids(self.logs):
            life = self.life.get(pid)
            if life is None:
                self.order.append(pid)
                life = self.life[pid] = {"process": name, "host": host, "pid": pid, "born": now, "series": [],
                                         "settled": None, "warm": None, "last": None}
            rss = _rss_mb(pid)
            if rss is None:
                continue
            point = (round(now - self.started, 1), round(rss, 1))
            age = now - life["born"]
            if life["settled"] is None and age >= RSS_SETTLE_S:
                life["settled"] = point
            if life["warm"] is None and age >= RSS_WARMUP_S:
                life["warm"] = point
            life["last"] = point
            series = life["series"]
            if not series or point[0] - series[-1][0] >= RSS_EVERY_S:
                series.append(point)

    def lives(self) -> list[dict]:
        """Every life seen, in order: ``process``, ``host``, ``pid``, ``born_s`` (s after sampling began),
        ``settled``, ``warm`` and ``last`` ([s, MB] or None), ``growth_mb`` (last - warm, None for a life not
        measured: fewer than :data:`RSS_WINDOW_MIN_S` after its warm-up) and ``series`` ([s, MB] every
        :data:`RSS_EVERY_S`)."""
        out = []
        for pid in self.order:
            life = self.life[pid]
            warm, last = life["warm"], life["last"]
            measured = warm is not None and last[0] - warm[0] >= RSS_WINDOW_MIN_S
            out.append({"process": life["process"], "host": life["host"], "pid": pid,
                        "born_s": round(life["born"] - self.started, 1), "settled": life["settled"], "warm": warm,
                        "last": last, "growth_mb": round(last[1] - warm[1], 1) if measured else None,
                        "series": life["series"]})
        return out

    def window_changes(self) -> dict[str, list[float]]:
        """Process -> the growth (MB) of each of its lives from the end of its warm-up to its end (lives measured
        only: at least :data:`RSS_WINDOW_MIN_S` after the warm-up)."""
        out: dict[str, list[float]] = {}
        for life in self.lives():
            if life["growth_mb"] is not None:
                out.setdefault(life["process"], []).append(life["growth_mb"])
        return out

    def changes(self) -> dict[str, list[float]]:
        """Process -> the change (MB) of each of its lives from its settled sample (:data:`RSS_SETTLE_S` after its
        start) to its end."""
        out: dict[str, list[float]] = {}
        for life in self.lives():
            if life["settled"] is not None:
                out.setdefault(life["process"], []).append(round(life["last"][1] - life["settled"][1], 1))
        return out


class ChaosRun:
    """One chaos run: the network, the hosts, the schedule carried out, and what was measured."""

    def __init__(self, plan, duration_s: float, seed: int, out: Path, say=print, kinds=None, faults: bool = True):
        self.duration_s, self.seed, self.out, self.say = duration_s, seed, Path(out), say
        # the hosts are namespaces of their own: no other run shares their network, whatever the domain
        self.plan = chaos_plan(plan, duration_s, plan.ros.domain_id if plan.ros.domain_id is not None else 42)
        # faults=False: the same run without a fault (the soak benchmark's quiet run)
        self.schedule = make_schedule(self.plan, duration_s, seed, kinds=kinds) if faults else []
        self.logs = self.out / "logs"
        self.done: list[dict] = []  # what was carried out, with wall times
        self.codes: dict[str, int | None] = {}
        self.namespaces: list[str] = []

    def _control(self, host: str, line: str) -> None:
        with open(self.logs / f"control-{host}.txt", "a") as fh:
            fh.write(line + "\n")

    def _act(self, net: TestNetwork, fault: Fault, begin: bool, shapes: dict) -> None:
        plan = self.plan
        if fault.kind.endswith("_kill"):
            for process in sorted(processes_hit(plan, fault)):
                self._control(plan.process(process).host, f"{'kill' if begin else 'restart'} {process}")
        elif fault.kind == "partition":
            net.set_link(fault.target, up=not begin)
        else:
            delay, loss = shapes[fault.target]
            if fault.kind == "loss":
                loss = fault.value if begin else 0.0
            else:
                delay = fault.value if begin else 0.0
            shapes[fault.target] = (delay, loss)
            net.set_shape(fault.target, LinkShape(delay_ms=delay, loss=loss, seed=self.seed))

    def run(self) -> dict:
        """Build the network, run the hosts under the schedule, take everything down; the report."""
        self.out.mkdir(parents=True, exist_ok=True)
        self.logs.mkdir(exist_ok=True)
        plan_path = self.plan.save(self.out / "chaos-plan.yaml")
        hosts = list(self.plan.hosts)
        plant_host = self.plan.host_of(self.plan.plant.name)
        shaped = [h for h in hosts if h != plant_host]
        self.say(f"qsdc chaos: {len(self.schedule)} faults over {self.duration_s:g} s, seed {self.seed} "
                 f"({overlapping(self.schedule)} overlapping):")
        for fault in self.schedule:
            self.say("  " + fault.text())
        memory = Memory(self.logs, self.out / f"host-{self.plan.host_of(self.plan.plant.name)}.txt")
        started = time.monotonic()
        with TestNetwork(hosts, links={h: LinkShape(seed=self.seed + k) for k, h in enumerate(shaped)}) as net:
            self.namespaces = [net.namespace(h) for h in hosts]
            env = ros_env(self.plan.ros.domain_id, dict(os.environ, PYTHONUNBUFFERED="1", MPLBACKEND="Agg"))
            procs = {}
            for host in hosts:
                (self.logs / f"control-{host}.txt").write_text("")
                log = open(self.out / f"host-{host}.txt", "w")  # noqa: SIM115 (the host's output, while it runs)
                procs[host] = net.popen(host, [sys.executable, "-m", "qsdc_ros.cli", "host", "--plan",
                                               str(plan_path), "--name", host, "--out", str(self.out), "--control",
                                               str(self.logs / f"control-{host}.txt")],
                                        env=env, stdout=log, stderr=subprocess.STDOUT)
            t0 = self._wait_lockstep(procs, memory)
            self.say(f"qsdc chaos: the lockstep is under way ({time.monotonic() - started:.0f} s after the start)")
            actions = sorted([(f.start_s, 1, i, True) for i, f in enumerate(self.schedule)] +
                             [(f.end_s, 0, i, False) for i, f in enumerate(self.schedule)])
            shapes = {h: (0.0, 0.0) for h in shaped}
            for at, _order, index, begin in actions:
                while time.monotonic() < t0 + at:
                    memory.sample()
                    time.sleep(min(0.5, max(0.0, t0 + at - time.monotonic())))
                fault = self.schedule[index]
                self._act(net, fault, begin, shapes)
                self.done.append({"index": index, "begin": begin, "wall_ns": time.time_ns(),
                                  "at_s": round(time.monotonic() - t0, 2)})
            limit = time.monotonic() + 3 * self.duration_s + 300.0
            while any(p.poll() is None for p in procs.values()) and time.monotonic() < limit:
                memory.sample()
                time.sleep(0.5)
            self.codes = {h: p.poll() for h, p in procs.items()}
            self.pids = _pids(self.logs)
        self.wall_s = time.monotonic() - started
        self.memory = memory
        return check(self)

    def _wait_lockstep(self, procs, memory) -> float:
        """Until the run recorder's bag counts plant states (the lockstep is under way); its time."""
        from qsdc_ros.ros.recording.bag_dir import read_metadata

        deadline = time.monotonic() + self.plan.lockstep.startup_timeout + 120.0
        while time.monotonic() < deadline:
            memory.sample()
            try:
                info = read_metadata(self.out / "run")
                if any(t["topic_metadata"]["name"] == "/qsdc/plant/state" and t["message_count"] > 0
                       for t in info["topics_with_message_count"]):
                    return time.monotonic()
            except Exception:
                pass
            dead = {h: p.returncode for h, p in procs.items() if p.poll() is not None}
            if dead:
                raise RuntimeError(f"qsdc host exited before the lockstep began: {dead} (see {self.out}/host-*.txt)")
            time.sleep(0.2)
        raise RuntimeError(f"the lockstep did not begin within {self.plan.lockstep.startup_timeout + 120:.0f} s")


# --- the invariants --------------------------------------------------------------------------------------
def _steps_by_topic(recording, prefix: str) -> dict[str, dict[int, int]]:
    out: dict[str, dict[int, int]] = {}
    for topic, msg, log_time in recording.decoded([t for t in recording.topics() if t.startswith(prefix)],
                                                  log_time=True):
        out.setdefault(topic, {})[int(msg.step)] = log_time
    return out


def reported_counts(rec) -> tuple[dict[tuple[str, int], int], dict[tuple[str, int], int]]:
    """What the DERs say they published, from the ``published_to_der<j>`` counts of their /diagnostics statuses
    in the run recorder's bag.

    Returns
    -------
    counts : dict
        (DER node, destination) -> packets on that link, summed over the lives of the DER's process (a count that
        drops is a restarted process counting afresh; a killed life's last count is its last status, up to a
        second before it died: a lower bound).
    lives : dict
        (DER node, destination) -> the lives of its process the statuses show.
    """
    from qsdc_ros.ros.nodes.diagnostics import published_key

    series: dict[tuple[str, int], list[int]] = {}
    prefix = published_key(0)[:-1]
    for _topic, msg in rec.decoded(["/diagnostics"]):
        for status in msg.status:
            for kv in status.values:
                if kv.key.startswith(prefix) and kv.value.isdigit():
                    series.setdefault((status.name, int(kv.key[len(prefix):])), []).append(int(kv.value))
    counts, lives = {}, {}
    for key, values in series.items():
        total = current = 0
        lives[key] = 1
        for c in values:
            if c < current:  # a new life of the process
                total += current
                lives[key] += 1
            current = c
        counts[key] = total + current
    return counts, lives


def published_steps(columns: dict, telemetry: dict, source: int, destination: int,
                    skip_steps=()) -> np.ndarray:
    """The steps at which DER ``source`` published a packet to DER ``destination``, as the plant's records prove.

    A DER answers a step's measurement only after it sent its packets of the step to every neighbour the
    measurement lists as connected; the plant keeps the telemetry of every answer it got (late ones too) and,
    in the trajectory row of the step, which DERs were connected when it measured. So: the steps with the
    source's telemetry at which the destination was connected. Steps of ``skip_steps`` (scenario events, which
    change the connections after the row is written) are left out. A lower bound: a process killed after
    sending a step's packets and before its answer reached the plant sent packets this does not show.

    Parameters
    ----------
    columns : dict
        The plant's trajectories (``connected_<id>``, one row per step from step 0).
    telemetry : dict
        The plant's telemetry (``step``, ``phase_<id>``; NaN where a DER sent none).
    skip_steps : iterable of int

    Returns
    -------
    numpy.ndarray of int
        The steps, ascending.
    """
    connected = np.asarray(columns[f"connected_{destination}"]) == 1.0
    answered = np.zeros(len(connected), bool)
    steps = np.asarray(telemetry["step"], int)
    told = steps[~np.isnan(np.asarray(telemetry[f"phase_{source}"]))]
    answered[told[(told >= 0) & (told < len(answered))]] = True
    published = answered & connected
    skip = np.asarray([k for k in skip_steps if 0 <= k < len(published)], int)
    published[skip] = False
    return np.flatnonzero(published)


def step_times(held: dict[str, dict[int, int]]) -> tuple[np.ndarray, np.ndarray]:
    """When each step happened: (steps, the earliest log time of the step on any topic of ``held``, ns),
    ascending; the time of a step no topic holds is interpolated between its neighbours (:func:`numpy.interp`
    on these).

    ``held`` is topic -> {step: log time (ns)}: the eavesdropper's links and the run recorder's plant states
    (its state k is published as step k begins), each recorder timing the steps while the other was down; a
    step's time is at most any later step's (:meth:`~qsdc_ros.ros.recording.audit.Held.step_times`)."""
    return Held.from_times(held).step_times()


def listening(held: dict[int, int], gaps) -> list[tuple[float, float]]:
    """When the eavesdropper listened to one link: for each life of hers, (the log time of her first packet of
    the link, the last step she holds of it), the first life from the run's start, the last to its end (the
    plant starts once her readers are matched and ends while she runs):
    :func:`qsdc_ros.ros.recording.audit.windows`, the one definition every recorder's audit uses.

    Parameters
    ----------
    held : dict
        Step -> log time (ns) of the packets of the link she holds.
    gaps : list of (int, int)
        Her down times (:attr:`Recording.gaps`): the last log time of a file, the first of the next.

    Returns
    -------
    list of (float, float)
        (from, in ns; through, a step) per life that holds the link, ``-inf`` and ``inf`` at the run's ends.
    """
    if not held:
        return []
    return [(since, through) for since, through, _ in windows(Held.from_times({"link": held}, gaps), "link")]


def link_accounting(published, held: dict[int, int], when: tuple[np.ndarray, np.ndarray], gaps, cut=(),
                    killed=()) -> dict:
    """One link's packets: published (by the plant's records), recorded, and why each missing one is missing.

    Why, first by :func:`qsdc_ros.ros.recording.audit.classify` (what every recorder's audit says): her down
    time (``reader down``: published while she had no life, or after the last step she holds of a life),
    published before she met the writer again (``reader matched late``), or published while she listened to
    the link (:func:`listening`); of those, lost while a partition cut her off from the writer, lost with their
    killed writer, or lost otherwise (``dropped``: a real loss).

    Parameters
    ----------
    published : array_like of int
        Steps at which the link's writer published (:func:`published_steps`).
    held : dict
        Step -> log time (ns) of the packets of the link she holds.
    when : (numpy.ndarray, numpy.ndarray)
        :func:`step_times`: a missing packet's step happened at the interpolated time.
    gaps : list of (int, int)
        Her down times.
    cut : list of (int, int)
        Times (ns) her host and the writer's were cut apart (a partition of either): what the writer published
        then, or had on its way just before (:data:`CUT_SLACK_S`), never reached her, and the writer meets her
        again at its own time after the partition, as after her restart: a missing packet whose step happened
        from then to her first packet of the link after it was lost while she was cut off.
    killed : list of int
        Times (ns) the harness told the writer's host to SIGKILL its process (carried out from the host's
        control file a moment later): what it had on its way then (:data:`CUT_SLACK_S` either side), a frame
        lost and not yet resent, died with it.

    Returns
    -------
    dict
        ``published`` (the published steps and those she holds), ``recorded``, ``unanswered`` (held, of a
        step not among the published: its writer was killed before it answered the plant), ``lost_while_down``
        (reader down or matched late), ``lost_matched_late`` (of them, matched late), ``lost_while_cut_off``,
        ``lost_with_writer`` and ``lost_otherwise`` (counts), ``lost_otherwise_steps`` (the first 20) and
        ``missing`` (reason -> the steps, as :meth:`~qsdc_ros.ros.recording.audit.StepRanges.text`).
    """
    published = np.asarray(published, int)
    keys = np.fromiter(held, int, len(held))
    missing = StepRanges.of(published).difference(StepRanges.of(keys))
    why = classify(missing, Held.from_times({"link": held}, gaps), "link", when)
    listened = why.get(DROPPED, StepRanges()).steps()
    at = np.interp(listened, *when) if len(when[0]) else np.full(len(listened), -np.inf)
    cut_off = np.zeros(len(listened), bool)
    times = np.sort(np.fromiter(held.values(), float, len(held)))
    for start, end in cut:
        # from a little before the partition (what was still on its way) to her first packet after it
        after = times[np.searchsorted(times, end):]
        cut_off |= (at >= start - CUT_SLACK_S * 1e9) & (at <= (after[0] if len(after) else np.inf))
    died = np.zeros(len(listened), bool)
    for t in killed:
        died |= (at >= t - CUT_SLACK_S * 1e9) & (at <= t + CUT_SLACK_S * 1e9)
    other = ~cut_off & ~died
    unanswered = int(np.count_nonzero(~np.isin(keys, published)))
    down, late = len(why.get(DOWN, ())), len(why.get(LATE, ()))
    named = {**{r: why[r] for r in (DOWN, LATE) if r in why}, "cut off": StepRanges.of(listened[cut_off]),
             "with its killed writer": StepRanges.of(listened[~cut_off & died]),
             DROPPED: StepRanges.of(listened[other])}
    return {"published": len(published) + unanswered, "recorded": len(keys), "unanswered": unanswered,
            "lost_while_down": down + late, "lost_matched_late": late,
            "lost_while_cut_off": int(np.count_nonzero(cut_off)),
            "lost_with_writer": int(np.count_nonzero(~cut_off & died)),
            "lost_otherwise": int(np.count_nonzero(other)),
            "lost_otherwise_steps": [int(k) for k in listened[other][:20]],
            "missing": {r: s.text() for r, s in named.items() if s}}


def packet_accounting(plan, eve, rec, columns: dict, telemetry: dict, skip_steps=(), partitions=(),
                      kills=()) -> dict:
    """Channel packets published, recorded by the eavesdropper, lost while she was down or cut off or with
    their killed writer, lost otherwise, and the DERs' own counts (:func:`reported_counts`), per link
    (:func:`link_accounting`) and in total. ``partitions`` are (host, start ns, end ns) of the partitions
    carried out: one of her host or of a writer's (another) host cuts her off from that writer; ``kills`` are
    (process, ns) of the SIGKILLs.

    ``reported_exceeds`` names the links whose writer says it published more than the published count
    accounts for, beyond one packet per life of its process (sent, then killed before its answer reached
    the plant): packets the accounting could not see.
    """
    from qsdc_ros.plan import topics

    links = sorted((t for t in plan.reads("eavesdropper") if t.kind == "link"), key=lambda t: t.name)
    held = _steps_by_topic(eve, "/qsdc/channel/")
    when = step_times({**held, **_steps_by_topic(rec, topics.PLANT_STATE)})
    reported, lives = reported_counts(rec)
    totals = {"published": 0, "published_reported": 0, "recorded": 0, "unanswered": 0, "lost_while_eve_down": 0,
              "lost_while_eve_matched_late": 0, "lost_while_eve_cut_off": 0, "lost_with_killed_writer": 0,
              "lost_otherwise": 0}
    where, exceeds, by_link = [], [], {}
    hers = plan.host_of("eavesdropper")
    process_of = {n: p.name for p in plan.processes.values() for n in p.nodes}
    for topic in links:
        i, j = topic.link.source, topic.link.destination
        writer_host = plan.host_of(plan.ders()[i])
        cut = [(a, b) for host, a, b in partitions if writer_host != hers and host in (writer_host, hers)]
        killed = [t for process, t in kills if process == process_of[plan.ders()[i]]]
        one = link_accounting(published_steps(columns, telemetry, i, j, skip_steps), held.get(topic.name, {}),
                              when, eve.gaps, cut, killed)
        key = (plan.ders()[i], j)
        said = reported.get(key, 0)
        totals["published"] += one["published"]
        totals["published_reported"] += said
        totals["recorded"] += one["recorded"]
        totals["unanswered"] += one["unanswered"]
        totals["lost_while_eve_down"] += one["lost_while_down"]
        totals["lost_while_eve_matched_late"] += one["lost_matched_late"]
        totals["lost_while_eve_cut_off"] += one["lost_while_cut_off"]
        totals["lost_with_killed_writer"] += one["lost_with_writer"]
        totals["lost_otherwise"] += one["lost_otherwise"]
        if one["missing"]:
            by_link[topic.name] = one["missing"]
        if one["lost_otherwise"]:
            where.append(f"{topic.name}: {one['lost_otherwise']} lost while she listened (dropped), at steps "
                         f"{', '.join(map(str, one['lost_otherwise_steps']))}")
        if said > one["published"] + lives.get(key, 1):
            exceeds.append(f"{topic.name}: its writer says {said}, the records show {one['published']}")
    return {**totals, "lost_otherwise_where": where[:20], "reported_exceeds": exceeds[:20], "missing_by_link": by_link}


def packets_verdict(run, out: Path, columns: dict, eve, rec) -> tuple[bool, str, dict]:
    """The packet invariant of a finished run: (holds, its line, its figures: :func:`packet_accounting`)."""
    from qsdc_ros.engine.result import read_columns_csv

    telemetry = read_columns_csv(out / "telemetry.csv") if (out / "telemetry.csv").is_file() else {}
    events = json.loads((out / "summary.json").read_text()).get("events", []) \
        if (out / "summary.json").is_file() else []
    dt = float(run.plan.load_scenario().settings.dt)
    packets = packet_accounting(run.plan, eve, rec, columns, telemetry, [round(e["t"] / dt) for e in events],
                                partitions(run), kills_of(run)) \
        if columns and telemetry else {"lost_otherwise": None, "reported_exceeds": ["no trajectories"]}
    text = (f"{packets.get('published')} published (by the plant's records; the DERs' own counts: "
            f"{packets.get('published_reported')}), {packets.get('recorded')} recorded, "
            f"{packets.get('lost_while_eve_down')} lost while the eavesdropper was down (reader down, or "
            f"{packets.get('lost_while_eve_matched_late')} of them reader matched late: published before she met "
            f"their writer again), "
            f"{packets.get('lost_while_eve_cut_off')} while a partition cut her off from their writers, "
            f"{packets.get('lost_with_killed_writer')} on their way when their writer was killed, "
            f"{packets.get('lost_otherwise')} lost otherwise (dropped)"
            + "".join(f"; {w}" for w in (packets.get("lost_otherwise_where") or [])[:3])
            + "".join(f"; more reported than seen: {w}" for w in (packets.get("reported_exceeds") or [])[:3]))
    return packets["lost_otherwise"] == 0 and not packets["reported_exceeds"], text, packets


def recount(out, report_path) -> dict:
    """The packet invariant of a finished run counted again from its outputs (``out``, with its
    ``chaos-plan.yaml``) and its REPORT (the schedule carried out): after a change to the accounting, the same
    run judged by it. Returns the invariant (``ok``, ``detail`` and the figures)."""
    import types
    import warnings

    from qsdc_ros.engine.result import read_columns_csv
    from qsdc_ros.plan import load_plan
    from qsdc_ros.ros.recording.errors import IncompleteRecording
    from qsdc_ros.ros.recording.mcap_reader import Recording

    out = Path(out)
    report = json.loads(Path(report_path).read_text())
    run = types.SimpleNamespace(plan=load_plan(out / "chaos-plan.yaml"), done=report["carried_out"],
                                schedule=[Fault(**f) for f in report["faults"]])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", IncompleteRecording)
        eve, rec = Recording(out / "eve"), Recording(out / "run")
    ok, text, packets = packets_verdict(run, out, read_columns_csv(out / "trajectories.csv"), eve, rec)
    return {"ok": ok, "detail": text, **packets}


def clusters(faults: list[Fault]) -> list[list[int]]:
    """The faults (indices) in groups that overlap in time, chained: each group ends before the next begins."""
    groups: list[list[int]] = []
    end = None
    for index in sorted(range(len(faults)), key=lambda i: faults[i].start_s):
        if end is not None and faults[index].start_s < end:
            groups[-1].append(index)
            end = max(end, faults[index].end_s)
        else:
            groups.append([index])
            end = faults[index].end_s
    return groups


def restore_times(run, columns: dict, recording) -> list[dict]:
    """For each group of overlapping faults (:func:`clusters`): the wall time (s) from its end to the first plant
    state at which every DER is connected and within :data:`F_TOLERANCE` of :data:`F_NOMINAL`; ``judged`` False
    when the next group began first (the frequency had no quiet time to settle in)."""
    from qsdc_ros.plan import topics

    logged = sorted((int(m.step), t) for _, m, t in recording.decoded([topics.PLANT_STATE], log_time=True))
    steps, times = np.array([s for s, _ in logged], float), np.array([t for _, t in logged], float)
    ders = sorted(int(c.removeprefix("f_")) for c in columns if c.startswith("f_") and c[2:].isdigit())
    f = np.stack([np.asarray(columns[f"f_{i}"]) for i in ders])
    connected = np.stack([np.asarray(columns[f"connected_{i}"]) for i in ders])
    good = np.all(np.abs(f - F_NOMINAL) < F_TOLERANCE, axis=0) & np.all(connected == 1.0, axis=0)
    ends = {e["index"]: e["wall_ns"] for e in run.done if not e["begin"]}
    starts = {e["index"]: e["wall_ns"] for e in run.done if e["begin"]}
    groups = clusters(run.schedule)
    out = []
    for k, group in enumerate(groups):
        end = max(ends[i] for i in group)
        quiet_until = min(starts[i] for i in groups[k + 1]) if k + 1 < len(groups) else times[-1]
        step = int(np.interp(end, times, steps))  # the step the plant was at (recorder gaps interpolated)
        after = np.flatnonzero(good[step:]) + step
        restored = float(np.interp(after[0], steps, times)) if len(after) else float("inf")
        out.append({"faults": len(group), "restore_s": round(max(0.0, (restored - end) / 1e9), 2),
                    "quiet_s": round((quiet_until - end) / 1e9, 2), "judged": restored <= quiet_until})
    return out


def kills_of(run) -> list[tuple[str, int]]:
    """(process, ns) of each SIGKILL the run carried out."""
    return [(process, e["wall_ns"]) for e in run.done if e["begin"]
            for process in processes_hit(run.plan, run.schedule[e["index"]])]


def partitions(run) -> list[tuple[str, int, int]]:
    """(host, start ns, end ns) of each partition the run carried out (its end: the run's end if it never
    ended)."""
    begun, out = {}, []
    for e in run.done:
        fault = run.schedule[e["index"]]
        if fault.kind != "partition":
            continue
        if e["begin"]:
            begun[e["index"]] = e["wall_ns"]
        elif e["index"] in begun:
            out.append((fault.target, begun.pop(e["index"]), e["wall_ns"]))
    return out + [(run.schedule[i].target, t, time.time_ns()) for i, t in begun.items()]


def memory_verdict(memory: Memory) -> tuple[bool, str, dict]:
    """The memory invariant: no life of a process grew by more than :data:`RSS_LIMIT_MB` from the end of its
    warm-up (:data:`RSS_WARMUP_S` after its own start) to its end (the plant's last step, or its death). A run in
    which no life lived :data:`RSS_WINDOW_MIN_S` past its warm-up (shorter than their sum) measures nothing and
    says so: it holds, not judged.

    Returns
    -------
    (ok, text, figures)
        ``figures``: ``rss_growth_mb`` (process -> the growth of each measured life), ``rss_change_from_start_mb``
        (from :data:`RSS_SETTLE_S` after each start) and ``lives`` (:meth:`Memory.lives`).
    """
    window, changes = memory.window_changes(), memory.changes()
    figures = {"rss_growth_mb": window, "rss_change_from_start_mb": changes, "lives": memory.lives()}
    growths = [(g, name) for name, gs in window.items() for g in gs]
    if not growths:
        return True, (f"not judged: no process life ran {RSS_WARMUP_S:g} s of warm-up and {RSS_WINDOW_MIN_S:g} s "
                      f"after it (the run is too short to show a trend)"), figures
    worst, name = max(growths)
    start = max(((abs(c), n) for n, cs in changes.items() for c in cs), default=(0.0, "-"))
    return worst <= RSS_LIMIT_MB, (
        f"{len(growths)} process lives measured, largest RSS growth {worst:.1f} MB ({name}) from the end of each "
        f"life's warm-up ({RSS_WARMUP_S:g} s after its own start) to its end (limit {RSS_LIMIT_MB:g} MB); "
        f"{start[0]:.1f} MB ({start[1]}) from {RSS_SETTLE_S:g} s after each start, the warm-up included"), figures


class Verdicts:
    """The invariants of a chaos run as they are judged: each a line for a person and a field of the report."""

    def __init__(self):
        self.lines: list[str] = []
        self.invariants: dict[str, dict] = {}

    def __call__(self, name: str, ok: bool, text: str, **figures) -> None:
        self.invariants[name] = {"ok": bool(ok), "detail": text, **figures}
        self.lines.append(f"{'ok  ' if ok else 'FAIL'} {name}: {text}")


def _run_verdicts(run: ChaosRun, verdict: Verdicts) -> None:
    """``run_completes`` (the plant's host exited 0 after "run complete") and ``every_host_reports``."""
    out, plan = run.out, run.plan
    texts = {h: (out / f"host-{h}.txt").read_text(errors="replace") for h in plan.hosts}
    plant_host = plan.host_of(plan.plant.name)
    complete = run.codes.get(plant_host) == 0 and "run complete" in texts[plant_host]
    verdict("run_completes", complete, f"the plant's host {plant_host} exited {run.codes.get(plant_host)}"
            f"{' after the run completed' if complete else ''} ({run.wall_s:.0f} s of wall time)")
    reports = {h: next((ln for ln in texts[h].splitlines() if ln.startswith(f"qsdc host {h}: run ")), None)
               for h in plan.hosts}
    verdict("every_host_reports", all(run.codes[h] == 0 and reports[h] for h in plan.hosts),
            "; ".join(f"{h}: exit {run.codes[h]}, {reports[h] or 'no report'}" for h in plan.hosts))


def _bag_verdict(run: ChaosRun, recordings: dict, verdict: Verdicts) -> None:
    """``bags_open``: rosbags reads every bag as we do, at most one file per kill of its recorder (and one more),
    every killed file marked incomplete, the last closed cleanly."""
    from rosbags.rosbag2 import Reader

    plan = run.plan
    bags: dict[str, dict[str, Any]] = {}  # recording -> its figures
    for name, recording in recordings.items():
        opened: int | str  # the messages read, or why the bag did not open
        try:
            with Reader(run.out / name) as reader:
                opened = sum(1 for _ in reader.messages())
        except Exception as exc:
            opened = f"{exc.__class__.__name__}: {exc}"
        marked = sum(1 for p in recording.problems if ": incomplete: its writer was killed" in p)
        kills = sum(1 for f in run.schedule if (f.kind == "eve_kill" and name == "eve")
                    or (f.kind == "recorder_kill" and name == "run")
                    or (f.kind == "host_kill" and any(plan.node(n).role == ("eavesdropper" if name == "eve" else
                                                                            "recorder")
                                                      for p in plan.processes_on(f.target) for n in p.nodes)))
        last_clean = not any(p.startswith(f"{recording.files[-1]}:") for p in recording.problems
                             if "nothing recorded from" not in p and "lacks" not in p)
        bags[name] = {"files": len(recording.files), "rosbags_messages": opened, "read_messages":
                      len(recording.messages), "kills": kills, "marked_incomplete": marked,
                      "last_file_clean": last_clean}
    # a life killed before it opened its file leaves none: at most one file per kill, and one more
    verdict("bags_open", all(b["rosbags_messages"] == b["read_messages"] and b["files"] <= b["kills"] + 1
                             and b["marked_incomplete"] == b["files"] - 1 and b["last_file_clean"]
                             for b in bags.values()),
            "; ".join(f"{n}: {b['files']} files ({b['kills']} kills), rosbags reads {b['rosbags_messages']} "
                      f"messages as we do, {b['marked_incomplete']} killed files marked incomplete, the last "
                      f"{'closed cleanly' if b['last_file_clean'] else 'NOT closed cleanly'}"
                      for n, b in bags.items()), bags=bags)


def _restore_verdict(run: ChaosRun, columns, rec, verdict: Verdicts) -> None:
    """``frequency_restored``: every DER back within F_TOLERANCE of F_NOMINAL at most RESTORE_LIMIT_S after each
    group of overlapping faults."""
    restore = restore_times(run, columns, rec) if columns else []
    judged = [r for r in restore if r["judged"]]
    # a group whose frequency was not back before the next group began is judged only if that quiet time was
    # longer than the limit (then it fails)
    late = [r for r in restore if not r["judged"] and r["quiet_s"] >= RESTORE_LIMIT_S]
    worst = max((r["restore_s"] for r in judged), default=float("inf"))
    if not run.schedule:
        verdict("frequency_restored", True, "no faults in this run: nothing to restore", worst_restore_s=None,
                groups=[])
        return
    verdict("frequency_restored", bool(judged) and worst <= RESTORE_LIMIT_S and not late,
            f"every DER connected and within {F_TOLERANCE} Hz of {F_NOMINAL:g} Hz at most {worst:.1f} s after "
            f"each group of overlapping faults ended (limit {RESTORE_LIMIT_S:g} s; {len(judged)} of "
            f"{len(restore)} groups judged, the others followed by the next group before they settled"
            + (f", {len(late)} not restored in a quiet time of {RESTORE_LIMIT_S:g} s" if late else "") + ")",
            worst_restore_s=worst, groups=restore)


def _left_verdict(run: ChaosRun, verdict: Verdicts) -> None:
    """``nothing_left``: every process of the run ended, every namespace removed."""
    alive = [f"{name} ({pid})" for _h, name, pid in run.pids if os.path.exists(f"/proc/{pid}")]
    names = subprocess.run(["ip", "netns", "list"], capture_output=True, text=True).stdout
    left = [ns for ns in run.namespaces if ns in names]
    verdict("nothing_left", not alive and not left,
            f"{len(run.pids)} processes ended, {len(run.namespaces)} namespaces removed"
            + (f"; still there: {alive + left}" if alive or left else ""))


def check(run: ChaosRun) -> dict:
    """The invariants of a finished chaos run, each a line and a field of the report."""
    import warnings

    from qsdc_ros.engine.result import read_columns_csv
    from qsdc_ros.ros.recording.errors import IncompleteRecording
    from qsdc_ros.ros.recording.mcap_reader import Recording

    out, plan, verdict = run.out, run.plan, Verdicts()
    _run_verdicts(run, verdict)
    columns = read_columns_csv(out / "trajectories.csv") if (out / "trajectories.csv").is_file() else {}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", IncompleteRecording)
        eve, rec = Recording(out / "eve"), Recording(out / "run")
    ok, text, packets = packets_verdict(run, out, columns, eve, rec)
    verdict("packets", ok, text, **packets)
    _bag_verdict(run, {"eve": eve, "run": rec}, verdict)
    _restore_verdict(run, columns, rec, verdict)
    _left_verdict(run, verdict)
    ok, text, figures = memory_verdict(run.memory)
    verdict("memory", ok, text, **figures)
    inv = verdict.invariants
    return {"seed": run.seed, "duration_s": run.duration_s, "wall_s": round(run.wall_s, 1),
            "plan": {"scenario": plan.scenario, "hosts": {h: [p.name for p in plan.processes_on(h)]
                                                           for h in plan.hosts}},
            "faults": [asdict(f) for f in run.schedule],
            "faults_by_kind": {k: sum(1 for f in run.schedule if f.kind == k) for k in KINDS},
            "overlapping": overlapping(run.schedule), "carried_out": run.done,
            "lost_otherwise": packets.get("lost_otherwise"), "invariants": inv,
            "ok": all(v["ok"] for v in inv.values()), "lines": verdict.lines}


def run_chaos(plan, duration_s: float, seed: int, out, report_path=None, say=print, kinds=None) -> dict:
    """Run ``plan`` under a chaos schedule (of ``kinds`` of faults, default all); print the invariants; write
    ``report_path`` (JSON) if given."""
    report = ChaosRun(plan, duration_s, seed, Path(out), say, kinds=kinds).run()
    for line in report["lines"]:
        say(line)
    if report_path:
        Path(report_path).parent.mkdir(parents=True, exist_ok=True)
        Path(report_path).write_text(json.dumps(report, indent=2, default=str) + "\n")
    return report


if __name__ == "__main__":  # python -m testbed.chaos recount RUN_DIR REPORT
    if len(sys.argv) != 4 or sys.argv[1] != "recount":
        sys.exit("usage: python -m testbed.chaos recount RUN_DIR REPORT   (the packet invariant of a finished run, "
                 "counted again)")
    verdict = recount(sys.argv[2], sys.argv[3])
    print(f"{'ok  ' if verdict['ok'] else 'FAIL'} packets: {verdict['detail']}")
    sys.exit(0 if verdict["ok"] else 1)
