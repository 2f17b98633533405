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
