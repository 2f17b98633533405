"""Benchmarks (``qsdc bench ...``): timings measured here, never asserted by tests."""

from __future__ import annotations

import time

import numpy as np

from .quantum.register import LocalRegister
from .quantum.states import qubit_state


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


def bench_quantum(dt: float = 0.01, seed: int = 0) -> dict:
    """Time one step of a 4-qubit local register: fast path vs ``qutip.mesolve``.

    The register is one own qubit and three neighbour copies (random pure states);
    both solve the same unit-rate Lindbladian with Rz pinning and three swaps over
    one step ``dt`` (s).

    Returns
    -------
    dict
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
    return {"register_qubits": 4, "dt_s": dt, "fast_step_s": fast, "fast_exact_step_s": fast_exact,
            "mesolve_step_s": slow, "ratio": slow / fast, "ratio_exact": slow / fast_exact}


def bench_grid(t_end: float = 60.0, controller: str = "qsdc", scenario_name: str = "ac-step-load") -> dict:
    """Wall time of an in-process run of ``scenario_name`` (default: 60 s of ac-step-load, QSDC,
    exact expectations) and its real-time factor (simulated s per wall s)."""
    from .engine import run_inproc
    from .scenario import load_scenario

    scenario = load_scenario(scenario_name, {"t_end": str(t_end), "shots": "0"})
    result = run_inproc(scenario, controller)
    return {"scenario": scenario_name, "controller": controller, "steps": scenario.n_steps,
            "sim_s": t_end, "wall_s": result.wall_s, "rtf": t_end / result.wall_s,
            "step_us": 1e6 * result.wall_s / scenario.n_steps}


def _roles(plan, process: str) -> str:
    """What a process hosts, for the CPU table: ``ders``, ``plant``, ... or ``plant+recorder`` when mixed."""
    roles = sorted({"ders" if n.role == "der" else n.role for n in plan.nodes_of(process)})
    return "+".join(roles)


def _ros_pass(plan) -> dict:
    import tempfile
    from pathlib import Path

    from .ros.launcher import RosRun
    from .ros.mcap_io import Recording
    from .ros.process import plan_scenario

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
        n_steps = plan_scenario(plan).n_steps
        files = [out / n.file for n in plan.nodes.values() if n.file]
        messages = sum(len(Recording(f).messages) for f in files if f.exists())
        cpu: dict[str, float] = {}
        for process in plan.processes:
            label = _roles(plan, process)
            cpu[label] = cpu.get(label, 0.0) + (cpu1.get(process, 0) - cpu0.get(process, 0)) / steps
    return {"step_s": (t1 - t0) / steps, "messages_per_step": messages / n_steps, "cpu_s_per_step": cpu}


def bench_ros(ders_per_process: int = 1, scenario: str = "ac-step-load", plan_path=None, t_end: float = 10.0,
              dt: float = 0.01, executor: str = "events", compose=None) -> dict:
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
    dict
        ``rtf`` (simulated s per wall s), ``step_s`` (s), ``messages_per_step`` (recorded), ``floor_step_s``
        (s), ``ratio_to_floor`` = floor_step_s / step_s, and the CPU seconds per step by role of both runs
        (``cpu_s_per_step``, ``floor_cpu_s_per_step``).
    """
    from dataclasses import replace

    from .control.registry import controller_kind
    from .plan import build_plan, load_plan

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
           "cpu_s_per_step": real["cpu_s_per_step"]}
    if controller_kind(plan.controller).link == "quantum":  # the floor sends the same quantum packets
        floor = _ros_pass(replace(plan, controller="floor"))
        out.update(floor_step_s=floor["step_s"], ratio_to_floor=floor["step_s"] / real["step_s"],
                   floor_cpu_s_per_step=floor["cpu_s_per_step"])
    return out
