"""The benchmarks ``qsdc bench ...`` runs: timings measured here, never asserted by tests.

Each ``bench_*`` function returns a :class:`~testbed.results.BenchResult` (its figures and their table). The ROS
layer is imported by the benchmarks that start ROS runs (it brings rclpy); ``qutip`` by :func:`bench_quantum`.
"""

from __future__ import annotations

import json
import os
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np

from qsdc_ros.control.registry import controller_kind
from qsdc_ros.engine import run_inproc
from qsdc_ros.plan import build_plan, load_plan, topics
from qsdc_ros.quantum.register import LocalRegister
from qsdc_ros.quantum.states import qubit_state
from qsdc_ros.scenario import load_scenario

from .netns import LinkShape, NetnsError, TestNetwork, measure_relay, measure_rtt, ros_env, skip_reason
from .results import (
    GridBench,
    HostsBench,
    KeysBench,
    LinkBench,
    MemoryBench,
    NetnsBench,
    QuantumBench,
    RosBench,
    RosMemoryBench,
    ScaleBench,
    SoakBench,
)
from .scale_worker import rss_mb

#: the source tree this package lives in: the fresh processes of the benchmarks import it from there
SOURCE_TREE = Path(__file__).resolve().parent.parent


def _time_per_call(fn, min_seconds: float = 0.5, min_calls: int = 5) -> float:
    """Median over 5 batches of the time per call of ``fn`` (s)."""
    calls = min_calls
    while True:  # find a batch size that takes about min_seconds / 5
        start = time.perf_counter()
        for _ in range(calls):
            fn()
        elapsed = time.perf_counter() - start
        if elapsed > min_seconds / 5 or calls > 10 ** 6:
            break
        calls *= 4
    samples = []
    for _ in range(5):
        start = time.perf_counter()
        for _ in range(calls):
            fn()
        samples.append((time.perf_counter() - start) / calls)
    return float(np.median(samples))


def bench_quantum(dt: float = 0.01, seed: int = 0) -> QuantumBench:
    """Time one step of a 4-qubit local register: fast path vs ``qutip.mesolve``.

    The register is one own qubit and three neighbour copies (random pure states);
    both solve the same unit-rate Lindbladian with Rz pinning and three swaps over
    one step ``dt`` (s).

    Returns
    -------
    QuantumBench
        ``fast_step_s`` (first-order fast path, s), ``fast_exact_step_s`` (exact fast path, s),
        ``mesolve_step_s`` (s), ``ratio`` = mesolve / fast first-order, and ``ratio_exact``.
    """
    import qutip

    rng = np.random.default_rng(seed)
    states = [qubit_state(rng.uniform(0, np.pi), rng.uniform(-np.pi, np.pi)) for _ in range(4)]
    register = LocalRegister(states[0], states[1:])
    rotation = 0.3
    fast = _time_per_call(lambda: register.evolve(rotation, dt, "first-order"))
    fast_exact = _time_per_call(lambda: register.evolve(rotation, dt, "exact"))
    dims = [[2] * 4, [2] * 4]
    rho0 = qutip.Qobj(register.dense_state(), dims=dims)
    c_ops = [qutip.Qobj(u, dims=dims) for u in register.jump_operators(rotation)]
    hamiltonian = qutip.qzero(dims[0])
    options = {"progress_bar": False, "store_final_state": True}
    slow = _time_per_call(lambda: qutip.mesolve(hamiltonian, rho0, [0.0, dt], c_ops, options=options),
                          min_seconds=1.0, min_calls=2)
    return QuantumBench({"register_qubits": 4, "dt_s": dt, "fast_step_s": fast, "fast_exact_step_s": fast_exact,
                         "mesolve_step_s": slow, "ratio": slow / fast, "ratio_exact": slow / fast_exact})


def bench_grid(t_end: float = 60.0, controller: str = "qsdc", scenario_name: str = "ac-step-load") -> GridBench:
    """Wall time of an in-process run of ``scenario_name`` (default: 60 s of ac-step-load, QSDC,
    exact expectations) and its real-time factor (simulated s per wall s)."""
    scenario = load_scenario(scenario_name, {"t_end": str(t_end), "shots": "0"})
    result = run_inproc(scenario, controller)
    return GridBench({"scenario": scenario_name, "controller": controller, "steps": scenario.n_steps,
                      "sim_s": t_end, "wall_s": result.wall_s, "rtf": t_end / result.wall_s,
                      "step_us": 1e6 * result.wall_s / scenario.n_steps})


def _roles(plan, process: str) -> str:
    """What a process hosts, for the CPU table: ``ders``, ``plant``, ... or ``plant+recorder`` when mixed."""
    roles = sorted({"ders" if n.role == "der" else n.role for n in plan.nodes_of(process)})
    return "+".join(roles)


def bags_audit(out, plan) -> dict:
    """What each bag of a finished run (in ``out``) lacks of what its writers published, counted from the MCAP
    files read back against the writers' final statuses in the run bag's /diagnostics
    (:mod:`qsdc_ros.ros.tools.bag_audit`).

    Returns
    -------
    dict
        Per bag directory name: ``messages`` (what its files hold), ``published`` and ``topics`` (the messages its
        writers said they published on the topics checked, and how many topics), ``lost``, ``missing`` (topic ->
        reason -> steps), ``unverified`` (topics whose writers sent no final status), ``summary`` (its line) and,
        where its recorder's own audit says, ``udp_drops`` (datagrams its process's sockets dropped).
    """
    import warnings

    from qsdc_ros.ros.recording.errors import IncompleteRecording
    from qsdc_ros.ros.recording.mcap_reader import Recording
    from qsdc_ros.ros.tools.bag_audit import audit_recording, reports_of

    recordings = {}
    for node in plan.nodes.values():
        if node.file and (out / node.file).exists():
            with warnings.catch_warnings():  # what a bag lacks is what the audit says
                warnings.simplefilter("ignore", IncompleteRecording)
                recordings[node.file] = (node.role, Recording(out / node.file))
    runs = [r for role, r in recordings.values() if role == "recorder"]
    reports = reports_of(runs[0]) if runs else None
    audits: dict[str, dict[str, Any]] = {}
    for name, (_role, recording) in recordings.items():
        result = audit_recording(recording, reports, plan) if reports is not None else None
        audits[name] = {"messages": len(recording.messages)}
        if "udp_drops" in recording.audit_record:  # what its recorder's sockets dropped, as its own audit says
            audits[name]["udp_drops"] = int(recording.audit_record["udp_drops"])
        if result is not None:
            audits[name].update(
                published=result.published, topics=sum(1 for t in result.topics.values() if t.checked),
                lost=result.lost, unverified=result.unverified(), summary=result.summary(),
                missing={t: {r: steps.text() for r, steps in a.missing.items()} for t, a in result.topics.items()
                         if a.missing})
    return audits


def _ros_pass(plan) -> dict:
    from pathlib import Path

    from qsdc_ros.ros.launch.launcher import RosRun

    with tempfile.TemporaryDirectory(prefix="qsdc-bench-") as tmp:
        out = Path(tmp)
        run = RosRun(plan, out)
        marks = {}

        def on_progress(done, total):
            if "start" not in marks:
                marks["start"] = (time.perf_counter(), done, run.cpu_seconds())
            if done == total:
                marks["end"] = (time.perf_counter(), done, run.cpu_seconds())

        run.run(on_progress)
        (t0, s0, cpu0), (t1, s1, cpu1) = marks["start"], marks["end"]
        steps = s1 - s0
        n_steps = plan.load_scenario().n_steps
        bags = bags_audit(out, plan)
        messages = sum(b["messages"] for b in bags.values())
        cpu: dict[str, float] = {}
        for process in plan.processes:
            label = _roles(plan, process)
            cpu[label] = cpu.get(label, 0.0) + (cpu1.get(process, 0) - cpu0.get(process, 0)) / steps
    return {"step_s": (t1 - t0) / steps, "messages_per_step": messages / n_steps, "cpu_s_per_step": cpu,
            "bags": bags}


def bench_ros(ders_per_process: int = 1, scenario: str = "ac-step-load", plan_path=None, t_end: float = 10.0,
              dt: float = 0.01, executor: str = "events", compose=None) -> RosBench:
    """Real-time factor of a ROS run (default: 15-DER ac-step-load, QSDC, eavesdropper and recorder on), and
    its floor.

    Two runs of the same plan: the real one, and one whose DERs run the registry's ``floor`` controller
    (the same nodes, topics and message sizes, no computation in the DERs). Steps are timed from the
    plant's progress between its first and last step (startup and discovery excluded); CPU time per step
    is read from /proc for each process and summed by what the processes host.

    Parameters
    ----------
    ders_per_process : int
        DER nodes composed into one process (ignored with ``plan_path``).
    compose : list of str, optional
        ``NAME=NODES`` process groups, as ``qsdc plan --compose`` (ignored with ``plan_path``).
    scenario : str
        Scenario name or path (ignored with ``plan_path``).
    plan_path : path-like, optional
        A plan file to measure instead; its ``t_end`` and ``dt`` are replaced by the arguments.
    t_end, dt : float
        Simulated duration and step (s).
    executor : {"events", "single"}

    Returns
    -------
    RosBench
        ``rtf`` (simulated s per wall s), ``step_s`` (s), ``messages_per_step`` (recorded), ``floor_step_s``
        (s), ``ratio_to_floor`` = floor_step_s / step_s, the CPU seconds per step by role of both runs
        (``cpu_s_per_step``, ``floor_cpu_s_per_step``), and what each bag of both runs lacks of what its writers
        published, counted from the bags read back (``bags``, ``floor_bags``: :func:`bags_audit`).
    """
    timing = {"t_end": str(t_end), "dt": str(dt)}
    if plan_path:
        plan = load_plan(plan_path)
        plan = replace(plan, settings={**plan.settings, **timing})
    else:
        plan = build_plan(scenario, "qsdc", timing, ders_per_process=ders_per_process, executor=executor,
                          compose=compose)
    real = _ros_pass(plan)
    out = {"scenario": plan.scenario, "controller": plan.controller, "ders": len(plan.ders()),
           "processes": len(plan.processes), "ders_per_process": max(
               sum(1 for n in plan.nodes_of(p) if n.role == "der") for p in plan.processes),
           "hosts": len(plan.hosts), "dt_s": dt, "t_end_s": t_end, "executor": plan.ros.executor,
           "rtf": dt / real["step_s"], "step_s": real["step_s"], "messages_per_step": real["messages_per_step"],
           "cpu_s_per_step": real["cpu_s_per_step"], "bags": real["bags"]}
    if controller_kind(plan.controller).link == "quantum":  # the floor sends the same quantum packets
        floor = _ros_pass(replace(plan, controller="floor"))
        out.update(floor_step_s=floor["step_s"], ratio_to_floor=floor["step_s"] / real["step_s"],
                   floor_cpu_s_per_step=floor["cpu_s_per_step"], floor_bags=floor["bags"])
    return RosBench(out)


SCALE_MICROGRIDS = (5, 50, 500)


def _scale_worker(*args) -> dict:
    """:func:`testbed.scale_worker.scale_worker` ``(*args)`` in a fresh Python process that imports this source
    tree; its dict (through JSON on stdout)."""
    code = f"import json; from testbed.scale_worker import scale_worker; print(json.dumps(scale_worker(*{args!r})))"
    path = [str(SOURCE_TREE), *filter(None, [os.environ.get("PYTHONPATH")])]
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(path)}
    out = subprocess.run([sys.executable, "-c", code], check=True, capture_output=True, text=True, env=env)
    return json.loads(out.stdout.strip().splitlines()[-1])


#: DER nodes per process of the composed ROS runs of ``qsdc bench scale`` (two cores: a few processes)
SCALE_DERS_PER_PROCESS = 50


def bench_scale_ros(microgrids: int, t_end: float = 2.0) -> dict:
    """The ROS real-time factor of ac-ring with ``microgrids`` (3 DERs each), composed, eavesdropper and recorder
    on: at most :data:`SCALE_DERS_PER_PROCESS` DER nodes per process, timed as :func:`bench_ros` times its run
    (simulated s per wall s between the plant's first and last step).

    Returns
    -------
    dict
        ``ders``, ``processes``, ``rtf``, ``step_s`` (s), ``messages_per_step`` and ``cpu_s_per_step`` by role.
    """
    plan = build_plan("ac-ring", "qsdc", {"microgrids": str(microgrids), "t_end": str(t_end)},
                      ders_per_process=SCALE_DERS_PER_PROCESS)
    run = _ros_pass(plan)
    return {"ders": len(plan.ders()), "processes": len(plan.processes), "t_end_s": t_end,
            "rtf": plan_scenario_dt(plan) / run["step_s"], **run}


def plan_scenario_dt(plan) -> float:
    """The control step of a plan's scenario (s)."""
    return plan.load_scenario().settings.dt


def bench_scale(t_end: float = 10.0, microgrids=SCALE_MICROGRIDS, controller: str = "qsdc",
                ros_t_end: float = 2.0) -> ScaleBench:
    """In-process cost of ac-ring at M = 5, 50, 500 (15, 150, 1500 DERs), each M in a fresh subprocess, for
    ``t_end`` simulated s; ROS runs of ``ros_t_end`` simulated s at the two smallest sizes.

    Returns
    -------
    ScaleBench
        ``{"inproc": {"5": {"step_s", "rtf", "setup_s", "rss_mb", ...}, "50": ..., "500": ...},
        "ros": {"5": {"rtf": ...}, "50": {"rtf": ...}}, "exponent": ...}``: ``exponent`` is the fitted
        exponent a of step time ~ DERs^a between the two largest sizes; ``ros`` from :func:`bench_scale_ros`
        (composed ROS runs at the two smallest sizes).
    """
    inproc = {str(m): _scale_worker(m, t_end, controller) for m in microgrids}
    big, bigger = (inproc[str(m)] for m in sorted(microgrids)[-2:])
    exponent = float(np.log(bigger["step_s"] / big["step_s"]) / np.log(bigger["ders"] / big["ders"]))
    ros = {str(m): bench_scale_ros(m, ros_t_end) for m in sorted(microgrids)[:2]}
    return ScaleBench({"scenario": "ac-ring", "controller": controller, "t_end_s": t_end, "inproc": inproc,
                       "ros": ros, "exponent": exponent, "exponent_between": [big["ders"], bigger["ders"]]})


def bench_memory(microgrids: int = 500, t_end: float = 300.0, controller: str = "qsdc") -> MemoryBench:
    """Memory of a long in-process ac-ring run (fresh subprocess): is it flat while the rows stream to disk?

    Returns
    -------
    MemoryBench
        :func:`~testbed.scale_worker.scale_worker`'s figures plus ``rss_start_mb`` and ``rss_end_mb``
        (resident MB at the first and last sample of the steps), ``rss_max_steps_mb`` (largest sample during the
        steps), ``growth_mb`` (end - start) and ``growth_mb_per_sim_s`` (least-squares slope of the samples, MB per
        simulated s).
    """
    out = _scale_worker(microgrids, t_end, controller)
    trace = np.array(out["rss_trace"])
    slope = float(np.polyfit(trace[:, 0], trace[:, 1], 1)[0]) if len(trace) > 1 else 0.0
    out.update(rss_start_mb=float(trace[0, 1]), rss_end_mb=float(trace[-1, 1]),
               rss_max_steps_mb=float(trace[:, 1].max()), growth_mb=float(trace[-1, 1] - trace[0, 1]),
               growth_mb_per_sim_s=slope)
    return MemoryBench(out)


def bench_memory_ros(scenario: str = "ac-plug-and-play", t_end: float = 300.0, ders_per_process: int = 15,
                     every_s: float = 2.0, progress=None) -> RosMemoryBench:
    """Resident memory of every process of a long ROS run (eavesdropper and recorder on), sampled every
    ``every_s`` s of wall time while the lockstep runs; ``progress(done, total)`` is called with the plant's
    steps.

    Returns
    -------
    RosMemoryBench
        Per process: ``start_mb`` (the first sample after 5 % of the steps: set-up and first chunks done),
        ``end_mb`` (the last sample before the run's end), ``max_mb`` and ``growth_mb`` (end - start); and
        ``wall_s``, the recordings' message counts (``recorded``: messages, and whether the file was closed),
        ``packets`` (the eavesdropper's channel packets against the DERs' own counts, see
        :func:`_packets_against_published`) and ``disconnects`` (the plant's "did not answer" events).
    """
    from pathlib import Path

    from qsdc_ros.plan import build_plan
    from qsdc_ros.ros.launch.launcher import RosRun
    from qsdc_ros.ros.recording.mcap_reader import Recording

    plan = build_plan(scenario, None, {"t_end": str(t_end)}, ders_per_process=ders_per_process)
    with tempfile.TemporaryDirectory(prefix="qsdc-bench-memory-") as tmp:
        out = Path(tmp)
        run = RosRun(plan, out)
        samples: dict[str, list[tuple[float, float]]] = {}
        on_progress, progress = progress, {"done": 0, "total": 1}
        stop = threading.Event()

        def sample():
            while not stop.wait(every_s):
                frac = progress["done"] / progress["total"]
                if 0.05 <= frac < 1.0:
                    for name, proc in list(run.children.items()):
                        rss = rss_mb(proc.pid)
                        if rss is not None:
                            samples.setdefault(name, []).append((frac, rss))

        sampler = threading.Thread(target=sample, daemon=True)
        sampler.start()
        started = time.perf_counter()
        try:
            def on_step(done: int, total: int) -> None:
                progress.update(done=done, total=total)
                if on_progress is not None:
                    on_progress(done, total)

            run.run(on_step)
        finally:
            stop.set()
            sampler.join()
        wall = time.perf_counter() - started
        recorded, recordings = {}, {}
        for node in plan.nodes.values():
            if node.file:
                rec = recordings[node.role] = Recording(out / node.file)
                recorded[node.file] = {"messages": len(rec.messages), "complete": rec.complete}
        packets = _packets_against_published(recordings["eavesdropper"], recordings["recorder"])
        log = out / "logs" / "plant.log"
        disconnects = log.read_text().count("did not answer") if log.exists() else None
    per_process = {name: {"start_mb": pts[0][1], "end_mb": pts[-1][1], "max_mb": max(r for _, r in pts),
                          "growth_mb": pts[-1][1] - pts[0][1], "samples": len(pts)}
                   for name, pts in samples.items() if pts}
    return RosMemoryBench({"scenario": scenario, "t_end_s": t_end, "ders_per_process": ders_per_process,
                           "wall_s": wall, "processes": per_process, "recorded": recorded, "packets": packets,
                           "disconnects": disconnects})


def _packets_against_published(eve, run) -> dict:
    """The eavesdropper's channel packets against what the DERs say they published.

    Parameters
    ----------
    eve, run : Recording
        The eavesdropper's recording (every link tapped) and the run recorder's (with /diagnostics, whose
        final status of each DER carries its ``packets_published``).

    Returns
    -------
    dict
        ``published`` (the DERs' final counts, summed), ``recorded`` (channel packets in ``eve``) and
        ``ders_reporting`` (DERs whose final status was recorded).
    """
    final = {}
    for _topic, msg in run.decoded([topics.DIAGNOSTICS]):
        for status in msg.status:
            values = {kv.key: kv.value for kv in status.values}
            if "final" in values and "packets_published" in values:
                final[status.name] = int(values["packets_published"])
    recorded = sum(eve.count(t) for t in eve.topics() if t.startswith(topics.CHANNEL_PREFIX + "/"))
    return {"published": sum(final.values()), "recorded": recorded, "ders_reporting": len(final)}


def bench_hosts(plan_path, t_end: float = 10.0, delay_ms: float = 0.0, loss: float = 0.0) -> HostsBench:
    """Real-time factor of a multi-host plan, its hosts emulated on this machine in network namespaces.

    Every host of the plan becomes a namespace of :class:`testbed.netns.TestNetwork` (root only) running
    ``qsdc host`` for its share; with ``delay_ms`` / ``loss`` every pair of hosts is ``delay_ms`` (ms) and
    ``loss`` apart (half of each on every host's link). The step time is the plant's lockstep wall time
    (``summary.json``'s ``wall_s``, start-up excluded) over the steps; CPU per role from /proc of every
    process of the run (the PIDs are the machine's).

    Returns
    -------
    HostsBench
        ``hosts``, ``delay_ms``, ``loss``, ``rtf``, ``step_s`` (s), ``wall_s`` (s, the whole run with start-up),
        ``disconnects`` (the plant's "did not answer" events) and ``cpu_s_per_step`` by role.
    """
    import json
    import subprocess
    import sys
    from dataclasses import replace
    from pathlib import Path

    from qsdc_ros.plan import load_plan
    from qsdc_ros.ros.launch.isolation import free_domain

    from .netns import LinkShape, TestNetwork, skip_reason

    reason = skip_reason()
    if reason:
        raise NetnsError(f"cannot emulate hosts here: {reason}")
    plan = load_plan(plan_path)
    with tempfile.TemporaryDirectory(prefix="qsdc-bench-hosts-") as tmp, free_domain() as domain_id:
        plan = replace(plan, settings={**plan.settings, "t_end": str(t_end)}).with_ros(domain_id=domain_id)
        path, out = plan.save(Path(tmp) / "plan.yaml"), Path(tmp) / "run"
        hosts = list(plan.hosts)
        shape = LinkShape(delay_ms=delay_ms / 2, loss=1 - (1 - loss) ** 0.5, seed=1) if delay_ms or loss else None
        with TestNetwork(hosts, links={h: shape for h in hosts} if shape else None) as net:
            started = time.perf_counter()
            procs = {h: net.popen(h, [sys.executable, "-m", "qsdc_ros.cli", "host", "--plan", str(path), "--name", h,
                                      "--out", str(out), "--quiet"], env=ros_env(domain_id),
                                  stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL) for h in hosts}
            cpu: dict[str, float] = {}
            last: dict[str, float] = {}
            while any(p.poll() is None for p in procs.values()):
                last.update(_cpu_of_pid_files(out / "logs"))  # the latest reading of each before it goes
                time.sleep(0.5)
            wall = time.perf_counter() - started
        summary = json.loads((out / "summary.json").read_text())
        steps = round(t_end / summary["dt"])
        for process, seconds in last.items():
            label = _roles(plan, process)
            cpu[label] = cpu.get(label, 0.0) + seconds / steps
        disconnects = (out / "logs" / "plant.log").read_text().count("did not answer")
    return HostsBench({"hosts": len(hosts), "processes": len(plan.processes), "delay_ms": delay_ms, "loss": loss,
                       "t_end_s": t_end, "rtf": t_end / summary["wall_s"], "step_s": summary["wall_s"] / steps,
                       "wall_s": wall, "disconnects": disconnects, "cpu_s_per_step": cpu,
                       "exit": {h: p.returncode for h, p in procs.items()}}, plan=str(plan_path))


def _cpu_of_pid_files(logs) -> dict[str, float]:
    """User + system CPU time (s) of every process named in ``logs/pids*.txt`` that still runs (from /proc)."""
    from qsdc_ros.ros.launch.launcher import cpu_seconds_of

    out = {}
    for f in logs.glob("pids*.txt"):
        for line in f.read_text().splitlines():
            name, pid = line.split()
            seconds = cpu_seconds_of(int(pid))
            if seconds is not None:
                out[name] = seconds
    return out


def bench_netns(delay_ms: float = 5.0, rates_hz=(20_000, 50_000, 100_000, 200_000)) -> NetnsBench:
    """What the emulated network of the hosts tests costs (root only): round trips over a plain link and over a
    relay of ``delay_ms`` (ms) each way, and how many frames per second one relay forwards without loss.

    Returns
    -------
    NetnsBench
        ``plain_rtt_ms`` and ``shaped_rtt_ms`` (median and p99, ms) with the relay's ``added_ms`` (median shaped
        RTT minus 2 x delay), and per offered rate (frames/s) what :func:`testbed.netns.measure_relay` measured.
    """
    reason = skip_reason()
    if reason:
        raise NetnsError(f"cannot emulate hosts here: {reason}")

    def summary(times):
        ms = sorted(t * 1e3 for t in times if t is not None)
        return {"median": statistics.median(ms), "p99": ms[min(len(ms) - 1, int(0.99 * len(ms)))],
                "lost": sum(t is None for t in times)}

    with TestNetwork(["A", "B", "C"], links={"C": LinkShape(delay_ms=delay_ms, seed=3)}) as net:
        plain, shaped = summary(measure_rtt(net, "A", "B", count=200)), summary(measure_rtt(net, "A", "C", count=200))
    relay = {}
    for rate in rates_hz:
        with TestNetwork(["A", "B"], links={"B": LinkShape(delay_ms=1.0)}) as net:
            relay[rate] = measure_relay(net, "A", "B", rate_hz=rate, duration_s=1.0)
    return NetnsBench({"delay_ms": delay_ms, "plain_rtt_ms": plain, "shaped_rtt_ms": shaped,
                       "added_ms": shaped["median"] - 2 * delay_ms, "relay": relay})


def bench_link(block_pulses: float = 1e10, repeats: int = 20, per_pulse_pulses: int = 1_000_000) -> LinkBench:
    """What simulating the quantum links costs (:func:`qsdc_ros.link.bench.bench`): CPU time of one block-level
    block of ``block_pulses`` pulses (median of ``repeats``), the per-pulse path's pulses per CPU second, and what
    40 links at 1 GHz for 30 s cost at the block level.

    Returns
    -------
    LinkBench
        ``block_cpu_s``, ``cascade_cpu_s`` (the first block), ``block_pulses_per_cpu_s``,
        ``per_pulse_pulses_per_cpu_s``, ``cost_40_links_1ghz_30s_s`` (s), with the pulse counts.
    """
    from qsdc_ros.link.bench import bench

    b = bench(block_pulses=block_pulses, repeats=repeats, per_pulse_pulses=per_pulse_pulses)
    return LinkBench({"link": "GHz link at 25 km: eta_Bob 24 %, Y0 2e-5, e_det 2 %", "block_pulses": b.block_pulses,
                      "block_cpu_s": b.block_cpu_s, "cascade_cpu_s": b.cascade_cpu_s,
                      "block_pulses_per_cpu_s": b.block_pulses_per_cpu_s, "per_pulse_pulses": b.per_pulse_pulses,
                      "per_pulse_cpu_s": b.per_pulse_cpu_s, "per_pulse_detections": b.per_pulse_detections,
                      "per_pulse_pulses_per_cpu_s": b.per_pulse_pulses_per_cpu_s,
                      "cost_40_links_1ghz_30s_s": b.cost_s(links=40, clock_hz=1e9, seconds=30.0)})


def bench_keys(t_end: float = 10.0, scenario_name: str = "ac-step-load", repeats: int = 3,
               packets: int = 2000) -> KeysBench:
    """CPU cost per step of ``qsdc-keyed`` in process with the stream keys (BLAKE2b per link and step) and with
    one-time pads from the key pools (``key_mode = otp``), with and without check pairs (the best of ``repeats``
    runs of ``t_end`` simulated s), and of one Wegman-Carter tag and its check on a channel packet's bytes.

    Returns
    -------
    KeysBench
        ``step_us`` by mode (CPU us per step, every DER), ``link_step_us`` (per directed link), ``steps``,
        ``links``, ``wc_tag_us`` and ``hmac_tag_us`` (one tag of a 150-byte packet, us).
    """
    import hmac as _hmac

    from qsdc_ros.otp import OtpLinkKeys
    from qsdc_ros.otp.wegman_carter import tag as wc_tag

    modes = {"stream": {}, "otp": {"key_mode": "otp"}, "stream, checks 0.1": {"check_fraction": "0.1"},
             "otp, checks 0.1": {"key_mode": "otp", "check_fraction": "0.1"}}
    step_us, links, steps = {}, 0, 0
    for name, settings in modes.items():
        scenario = load_scenario(scenario_name, {"t_end": str(t_end), **settings})
        steps, links = scenario.n_steps, 2 * len(scenario.communication_edges)
        best = float("inf")
        for _ in range(repeats):
            cpu = time.process_time()
            run_inproc(scenario, "qsdc-keyed")
            best = min(best, time.process_time() - cpu)
        step_us[name] = 1e6 * best / steps
    data = bytes(range(150))
    keys = OtpLinkKeys([(1, 2)], 1, 64 * (packets + 2), lambda i, j: iter(()), 2, 0.01)
    stream = keys.stream(1, 2)
    pads = [pad for pad in (stream.pad(s) for s in range(packets)) if pad is not None]
    assert len(pads) == packets  # the pool holds a pad for every packet
    cpu = time.process_time()
    for pad in pads:
        wc_tag(stream.hash_key, pad, data)
    wc_us = 1e6 * (time.process_time() - cpu) / packets
    cpu = time.process_time()
    for _ in range(packets):
        _hmac.digest(b"k" * 32, data, "sha256")
    hmac_us = 1e6 * (time.process_time() - cpu) / packets
    return KeysBench({"scenario": scenario_name, "sim_s": t_end, "steps": steps, "links": links,
                      "step_us": step_us, "link_step_us": {k: v / links for k, v in step_us.items()},
                      "wc_tag_us": wc_us, "hmac_tag_us": hmac_us})


#: the soak benchmark's plan: the chaos runs' (docs/chaos.md): ac-ring of three microgrids, 9 DERs three to a
#: process, A: plant and recorder, B: der1-5, C: der6-9 and the eavesdropper
SOAK_HOSTS = ["A=plant,recorder", "B=der1-5", "C=der6-9,eavesdropper"]
#: the times (s after the run's start) at which the soak reports every process's resident memory (the last one:
#: its end, the plant's last step, when the run lasts longer)
SOAK_AT_S = (60.0, 600.0)


def soak_plan():
    """The soak benchmark's default plan (:data:`SOAK_HOSTS`)."""
    return build_plan("ac-ring", "qsdc", {"microgrids": "3"}, ders_per_process=3, hosts=SOAK_HOSTS, domain_id=7)


def _rss_at(lives: list[dict], t: float) -> float | None:
    """The resident memory (MB) of the life alive at ``t`` (s after the run's start): its sample nearest to ``t``;
    None when no life of the process was alive then."""
    best = None
    for life in lives:
        for at, mb in life["series"] + ([life["last"]] if life["last"] else []):
            if best is None or abs(at - t) < abs(best[0] - t):
                best = (at, mb)
    return None if best is None or abs(best[0] - t) > 15.0 else best[1]


def soak_figures(lives: list[dict]) -> dict:
    """Per process, from :meth:`testbed.chaos.Memory.lives`: ``rss_60_s_mb``, ``rss_end_mb`` and ``end_s`` (its
    last sample before the plant's last step), ``growth_mb`` (the largest growth of its measured lives from the end
    of their warm-up to their end; None if none was measured), ``lives`` and ``lives_measured``."""
    from .chaos import RSS_LIMIT_MB

    out = {}
    for name in dict.fromkeys(life["process"] for life in lives):
        own = [life for life in lives if life["process"] == name]
        last = max((life["last"] for life in own if life["last"]), default=None)
        growths = [life["growth_mb"] for life in own if life["growth_mb"] is not None]
        out[name] = {"rss_60_s_mb": _rss_at(own, SOAK_AT_S[0]), "rss_end_mb": last[1] if last else None,
                     "end_s": last[0] if last else None, "rss_600_s_mb": _rss_at(own, SOAK_AT_S[1]),
                     "growth_mb": max(growths) if growths else None, "lives": len(own),
                     "lives_measured": len(growths), "ok": max(growths) <= RSS_LIMIT_MB if growths else None}
    return out


def plot_soak(runs: dict, path) -> Path:
    """One panel per run (``runs``: label -> lives), one line per process (each life a segment of its colour),
    resident memory against time since the run's start; the run's warm-up boundary a dashed line, each restarted
    life's own a dot."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from .chaos import RSS_SETTLE_S, RSS_WARMUP_S

    fig, axes = plt.subplots(1, len(runs), figsize=(7 * len(runs), 4.8), sharey=True, squeeze=False)
    settled = [mb for lives in runs.values() for life in lives for t, mb in life["series"]
               if t >= life["born_s"] + RSS_SETTLE_S]
    for ax, (label, lives) in zip(axes[0], runs.items(), strict=True):
        colours: dict[str, str] = {}  # process -> its line colour
        for life in lives:
            if not life["series"]:
                continue
            name = life["process"]
            first = name not in colours
            colour = colours.setdefault(name, f"C{len(colours) % 10}")
            t, mb = zip(*life["series"], strict=True)
            ax.plot(t, mb, color=colour, lw=1.2, label=name if first else None)
            if life["warm"] and not first:  # a restarted life: where its own warm-up ends
                ax.plot(*life["warm"], "o", color=colour, ms=3)
        ax.axvline(RSS_WARMUP_S, color="k", ls="--", lw=0.8)
        ax.set_title(label)
        ax.set_xlabel("time since the run's start (s)")
        ax.grid(alpha=0.3)
    if settled:  # the scale of the settled memory (a process starting from nothing would flatten it)
        axes[0][0].set_ylim(min(settled) - 10.0, max(settled) + 5.0)
    for ax in axes[0]:
        ax.text(RSS_WARMUP_S, ax.get_ylim()[1], " warm-up ends (restarts: their own, a dot)", va="top", fontsize=8)
    axes[0][0].set_ylabel("resident memory (MB)")
    axes[0][-1].legend(fontsize=8, loc="lower right")
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def bench_soak(plan_path=None, duration_s: float = 600.0, seed: int = 5, modes=("quiet", "chaos"), out=None,
               say=print) -> SoakBench:
    """Resident memory of every process of a long ROS run across hosts (network namespaces, root), sampled every
    10 s, without faults (``quiet``) and under a chaos schedule (``chaos``, seed ``seed``), one run after the other.

    Each run is :class:`testbed.chaos.ChaosRun` of the plan (default :func:`soak_plan`) for ``duration_s`` s of
    real time; ``quiet`` is the same run with no fault. Into ``out`` (default a folder ``soak`` here) go each run's
    folder, ``soak.csv`` (mode, process, pid, s since the run's start, MB: every sample), ``soak.json`` (the
    figures and every life) and ``soak.png`` (:func:`plot_soak`).

    Returns
    -------
    SoakBench
        Per mode: ``processes`` (:func:`soak_figures`), ``memory`` (the chaos report's memory invariant: the
        same window and limit), ``ok`` (every invariant of the run), ``wall_s``.
    """
    import csv

    from . import chaos

    reason = skip_reason()
    if reason:
        raise NetnsError(f"cannot emulate hosts here: {reason}")
    plan = load_plan(plan_path) if plan_path else soak_plan()
    out = Path(out or "soak")
    out.mkdir(parents=True, exist_ok=True)
    figures: dict[str, Any] = {"duration_s": duration_s, "seed": seed, "warmup_s": chaos.RSS_WARMUP_S,
                               "limit_mb": chaos.RSS_LIMIT_MB, "modes": {}}
    lives = {}
    for mode in modes:
        say(f"qsdc bench soak: {mode} run of {duration_s:g} s")
        run = chaos.ChaosRun(plan, duration_s, seed, out / mode, say=say, faults=mode == "chaos")
        report = run.run()
        for line in report["lines"]:
            say(line)
        lives[mode] = run.memory.lives()
        memory = report["invariants"]["memory"]
        figures["modes"][mode] = {"processes": soak_figures(lives[mode]), "faults": len(run.schedule),
                                  "wall_s": report["wall_s"], "ok": report["ok"],
                                  "memory": {"ok": memory["ok"], "detail": memory["detail"]},
                                  "failed": [k for k, v in report["invariants"].items() if not v["ok"]]}
    with open(out / "soak.csv", "w", newline="") as fh:
        rows = csv.writer(fh)
        rows.writerow(["mode", "process", "pid", "t_s", "rss_mb"])
        for mode, ls in lives.items():
            for life in ls:
                for t, mb in life["series"]:
                    rows.writerow([mode, life["process"], life["pid"], t, mb])
    (out / "soak.json").write_text(json.dumps({**figures, "lives": lives}, indent=1) + "\n")
    plot_soak({f"{m} ({figures['modes'][m]['faults']} faults, seed {seed})" if m == "chaos" else "no faults": ls
               for m, ls in lives.items()}, out / "soak.png")
    figures["out"] = str(out)
    return SoakBench(figures)
