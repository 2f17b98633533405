"""One size of ``qsdc bench scale`` / ``qsdc bench memory``, run in a fresh Python process by
:mod:`testbed.bench`: only the standard library is imported before the timer starts, so that importing the
engine is one of the figures."""

from __future__ import annotations

import resource
import time


def scale_worker(microgrids: int, t_end: float, controller: str = "qsdc", samples: int = 20) -> dict:
    """One ac-ring size in this process (``qsdc bench scale`` runs it in a fresh subprocess per size).

    Returns
    -------
    dict
        ``ders``; ``import_s`` (importing the engine, s); ``setup_s`` (s from loading the scenario to the first
        step: scenario, plant and its droop equilibrium, controllers); ``step_s`` (wall s per control step);
        ``rtf`` (simulated s per wall s); ``rss_mb`` (peak resident set of the process, MB, metrics included);
        ``rss_trace`` ([simulated s, resident MB] sampled during the steps); ``engine_path``.
    """
    started = time.perf_counter()
    from qsdc_ros.engine import run_inproc  # timed: the import is one of the figures
    from qsdc_ros.scenario import load_scenario

    imported = time.perf_counter()
    scenario = load_scenario("ac-ring", {"microgrids": str(microgrids), "t_end": str(t_end)})
    loaded = time.perf_counter()
    dt = scenario.run_settings.dt
    trace = []

    def on_progress(done, total):
        trace.append([done * dt, rss_mb()])

    result = run_inproc(scenario, controller, on_progress)
    step_s = result.wall_s / scenario.n_steps
    return {"microgrids": microgrids, "ders": 3 * microgrids, "controller": controller, "t_end_s": t_end,
            "dt_s": dt, "import_s": imported - started, "setup_s": (loaded - imported) + result.setup_s,
            "step_s": step_s, "rtf": dt / step_s, "rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
            "rss_trace": trace, "engine_path": result.engine_path}


def rss_mb(pid: int | str = "self") -> float | None:
    """Resident set of process ``pid`` (MB; this process by default), None once it has gone."""
    try:
        with open(f"/proc/{pid}/status") as fh:
            for line in fh:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1]) / 1024.0
    except OSError:
        return None
    return None
