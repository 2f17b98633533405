"""Scalar metrics of a run, by scenario kind. Angles in rad, frequencies in Hz, voltages in V."""

from __future__ import annotations

from typing import Any

import numpy as np

from .control.convergence_bound import appendix_b_rate
from .grid.trajectory import Trajectory
from .schema.events import Connection, DroopChange, LoadStep, MixingEvent

#: AC restoration band: every connected DER within this of the nominal frequency (Hz)
AC_RESTORE_BAND_HZ = 0.01
#: DC restoration band: mean DER voltage within this fraction of V*
DC_RESTORE_BAND = 1e-3


def wrap_angle(angle):
    """Map an angle (rad) or array of angles to (-pi, pi]."""
    return np.pi - np.mod(np.pi - np.asarray(angle), 2 * np.pi)


def phase_metrics(ids, columns, target: float, edges=None) -> dict:
    """Final error and spread of the phases phi_i(t_end) (rad) against ``target`` (rad), and the convergence
    rate of ||phi - target|| with the Appendix B bound for the graph ``edges`` (see :func:`convergence_metrics`)."""
    traj = Trajectory.from_columns(columns)
    names = [f"phi_{i}" for i in ids]
    final = traj.row(-1)[traj.index(names)]
    out = {
        "final_phase_error": float(np.max(np.abs(wrap_angle(final - target)))),
        "final_phase_spread": float(np.max(final) - np.min(final)),
        "target_phase": float(target),
        "final_phases": {str(i): float(v) for i, v in zip(ids, final, strict=True)},
    }
    if edges is not None:
        out["convergence"] = convergence_metrics(traj, ids, target, edges)
    return out


#: the rate is measured while ||zeta|| stays above this fraction of ||zeta(0)|| (far above rounding)
RATE_FLOOR = 1e-8


def convergence_metrics(traj: Trajectory, ids, target: float, edges) -> dict:
    """How fast the phase errors zeta_i = phi_i - target (rad) decay, against paper Appendix B's bound.

    Appendix B: with eps = max_i |zeta_i(0)| < pi/2 and Laplacian L of the communication graph,
    V = ||zeta||^2 / 2 obeys dV/dt <= -2 mu V, mu = lambda_min(sinc(eps) I + sinc(2 eps) L), so
    ||zeta(t)|| <= ||zeta(0)|| e^{-mu t}.

    Returns
    -------
    dict
        ``epsilon`` (rad); ``bound_rate`` mu (1/s; None when eps >= pi/2); ``laplacian_min_eigenvalue``;
        ``mean_rate`` -ln(||zeta(T)|| / ||zeta(0)||) / T (1/s) and ``slowest_step_rate`` (the smallest
        -d ln||zeta|| / dt over one step, 1/s), both over t <= T, where T is the end of the run or the first
        time ||zeta|| falls below ``RATE_FLOOR`` ||zeta(0)||; ``rate_window_s`` T.
    """
    t = traj["t"]
    norm = traj.reduce([f"phi_{i}" for i in ids], lambda b: np.sqrt(np.sum(wrap_angle(b - target) ** 2, axis=1)))
    eps = float(np.max(np.abs(wrap_angle(traj.row(0)[traj.index([f"phi_{i}" for i in ids])] - target))))
    below = np.flatnonzero(norm < RATE_FLOOR * norm[0])
    end = int(below[0]) if len(below) else len(t) - 1
    out: dict[str, Any] = {"epsilon": eps, "rate_window_s": float(t[end] - t[0])}
    out.update(appendix_b_rate(ids, edges, eps))
    if end > 0 and norm[0] > 0:
        log_norm = np.log(norm[:end + 1])
        out["mean_rate"] = float(-(log_norm[-1] - log_norm[0]) / (t[end] - t[0]))
        out["slowest_step_rate"] = float(np.min(-np.diff(log_norm) / np.diff(t[:end + 1])))
    else:
        out["mean_rate"] = out["slowest_step_rate"] = None
    return out


def event_time(event) -> float:
    """When ``event`` takes effect (s): a mixing event's start, any other event's time."""
    return event.start if isinstance(event, MixingEvent) else event.at


def describe_event(event) -> str:
    """One line naming ``event`` for tables and plots, with its quantity and unit (kW or Ohm for load steps)."""
    if isinstance(event, LoadStep):
        if np.isfinite(event.resistance):
            return f"load step {event.resistance:g} Ohm at bus {event.bus}"
        return f"load step {event.power / 1e3:g} kW at bus {event.bus}"
    if isinstance(event, DroopChange):
        return f"droop of DER {event.der} -> {event.droop:g}"
    if isinstance(event, Connection):
        return f"DER {event.der} {'reconnects' if event.connected else 'disconnects'}"
    return f"qubits of DERs {list(event.ders)} mixed (r = {event.purity:g}, p = {event.probability:g})"


def segments(events, t_end: float) -> list[tuple[float, float, list[str]]]:
    """(start, end, descriptions) of the intervals between distinct event times."""
    times: dict[float, list[str]] = {}
    for e in events:
        times.setdefault(round(event_time(e), 9), []).append(describe_event(e))
    starts = sorted(times)
    return [(s, starts[k + 1] if k + 1 < len(starts) else t_end, times[s]) for k, s in enumerate(starts)]


def restore_time(t: np.ndarray, deviation: np.ndarray, band: float, start: float, end: float) -> float | None:
    """Time after ``start`` (s) from which ``deviation`` stays below ``band`` until ``end``; None if it never does
    (a NaN deviation, no DER connected, is not below the band)."""
    window = (t >= start - 1e-9) & (t <= end + 1e-9)
    tw, dw = t[window], deviation[window]
    if len(tw) == 0 or not dw[-1] < band:
        return None
    outside = np.flatnonzero(dw >= band)
    return 0.0 if len(outside) == 0 else float(tw[outside[-1] + 1] - start)


def spread(values: np.ndarray) -> float:
    """(max - min) / mean of the finite entries; NaN when there are none (no DER connected)."""
    v = values[np.isfinite(values)]
    return float((v.max() - v.min()) / v.mean()) if len(v) else float("nan")


def grid_metrics(scenario, columns: dict, ac: bool) -> dict:
    """The paper's criteria for a microgrid run, from its trajectory columns.

    Parameters
    ----------
    scenario : Scenario
        An ``ac`` or ``dc`` scenario (its parameters and events).
    columns : Trajectory or dict of str to ndarray
        Trajectory columns: ``t`` (s), ``f_<i>`` (Hz) and ``nP_<i>`` (Hz) for AC, or ``v_<i>`` (V),
        ``mI_<i>`` (V) and ``vbus_<b>`` (V) for DC. A long file-backed Trajectory is read in chunks.
    ac : bool
        True for the AC microgrid, False for the DC one.

    Returns
    -------
    dict
        AC: ``final_freq_dev_hz`` (Hz, largest over the DERs), ``freq_nadir_hz`` / ``freq_nadir_dev_hz`` (Hz),
        ``freq_nadir_time_s`` (s), ``final_sharing_hz`` (Hz), ``sharing_change_at_droop_events``. DC:
        ``final_voltage_dev`` and ``final_bus_voltage_dev`` (fractions of the nominal voltage),
        ``final_mean_voltage_v`` and ``voltage_nadir_v`` (V), ``droop_to_resistance``. Both:
        ``final_sharing_spread`` ((max - min) / mean of the sharing signal), ``restore_band`` (Hz or fraction),
        ``restore_time_s`` (s after each event, None when never restored) and ``events`` (per interval).
    """
    params = scenario.spec.params
    ids = params.ids
    traj = Trajectory.from_columns(columns)  # long runs: every pass below reads the rows in chunks
    t = traj["t"]
    value_names = [f"{'f' if ac else 'v'}_{i}" for i in ids]
    share_index = traj.index([f"{'nP' if ac else 'mI'}_{i}" for i in ids])
    nominal = params.frequency if ac else params.voltage
    if ac:
        deviation = traj.reduce(value_names, lambda b: np.nanmax(np.abs(b - nominal), axis=1))
        band = AC_RESTORE_BAND_HZ
    else:
        mean_value = traj.reduce(value_names, lambda b: np.nanmean(b, axis=1))
        deviation = np.abs(mean_value - nominal) / nominal
        band = DC_RESTORE_BAND
    segs = segments(scenario.spec.events, float(t[-1]))
    by_segment = _segment_metrics(traj, t, share_index, deviation, band, segs)
    last = traj.row(-1)
    out = {
        "final_sharing_spread": spread(last[share_index]),
        "restore_band": band,
        "events": by_segment,
        "restore_time_s": [s["restore_s"] for s in by_segment],
    }
    if ac:
        out.update(_ac_metrics(traj, t, last, value_names, share_index, nominal, segs, by_segment))
    else:
        out.update(_dc_metrics(params, traj, t, last, value_names, mean_value))
    return out


def _segment_metrics(traj, t: np.ndarray, share_index, deviation: np.ndarray, band: float, segs) -> list[dict]:
    """The metrics of each interval between events.

    Parameters
    ----------
    traj : Trajectory
        The run; ``t`` its times (s).
    share_index : ndarray of int
        The positions of the sharing columns (``nP_<i>``, Hz, or ``mI_<i>``, V).
    deviation : ndarray
        Per row, what must come back within ``band`` (Hz for AC, a fraction of V* for DC).
    segs : list of (float, float, list of str)
        The intervals (:func:`segments`).

    Returns
    -------
    list of dict
        Per interval: ``t_event`` (s), ``events``, ``restore_s`` (s after ``t_event``, None when not restored by
        the interval's end), ``sharing_at_end`` (mean of the sharing signal) and ``sharing_spread_at_end``.
    """
    by_segment = []
    for start, end, what in segs:
        k = min(np.searchsorted(t, end - 1e-9), len(t) - 1)
        share = traj.row(k)[share_index]
        by_segment.append({"t_event": start, "events": what, "restore_s": restore_time(t, deviation, band, start, end),
                           "sharing_at_end": float(np.nanmean(share)), "sharing_spread_at_end": spread(share)})
    return by_segment


def _ac_metrics(traj, t: np.ndarray, last: np.ndarray, value_names, share_index, nominal: float, segs,
                by_segment: list[dict]) -> dict:
    """The AC criteria of :func:`grid_metrics`.

    Parameters
    ----------
    traj : Trajectory
        The run; ``t`` its times (s), ``last`` its last row.
    value_names : list of str
        The DERs' frequency columns ``f_<i>`` (Hz).
    share_index : ndarray of int
        The positions of the sharing columns ``nP_<i>`` (Hz).
    nominal : float
        The nominal frequency (Hz).
    segs, by_segment : list
        The intervals between events (:func:`segments`) and their metrics (:func:`_segment_metrics`).

    Returns
    -------
    dict
        ``final_freq_dev_hz``, the nadir after t = 0 (``freq_nadir_hz``, ``freq_nadir_time_s``,
        ``freq_nadir_dev_hz``; NaN when no DER is ever connected), ``final_sharing_hz`` and
        ``sharing_change_at_droop_events``.
    """
    after0 = t > 0
    out: dict[str, Any] = {"final_freq_dev_hz": float(np.nanmax(np.abs(last[traj.index(value_names)] - nominal)))}
    low = traj.reduce(value_names, lambda b: np.nanmin(b, axis=1))[after0]
    if np.isfinite(low).any():  # rows with no DER connected are NaN and no nadir
        k = int(np.nanargmin(low))
        out["freq_nadir_hz"], out["freq_nadir_time_s"] = float(low[k]), float(t[after0][k])
    else:
        out["freq_nadir_hz"] = out["freq_nadir_time_s"] = float("nan")
    out["freq_nadir_dev_hz"] = float(nominal - out["freq_nadir_hz"])
    out["final_sharing_hz"] = float(np.nanmean(last[share_index]))
    droops = [s for s in segs if any(w.startswith("droop") for w in s[2])]
    out["sharing_change_at_droop_events"] = []
    for start, _end, what in droops:
        k = [s["t_event"] for s in by_segment].index(start)
        before = by_segment[k - 1]["sharing_at_end"] if k > 0 else float(np.nanmean(traj.row(0)[share_index]))
        after = by_segment[k]["sharing_at_end"]
        out["sharing_change_at_droop_events"].append(
            {"t_event": start, "events": what, "before_hz": before, "after_hz": after,
             "relative_change": abs(after - before) / before})
    return out


def _dc_metrics(params, traj, t: np.ndarray, last: np.ndarray, value_names, mean_value: np.ndarray) -> dict:
    """The DC criteria of :func:`grid_metrics`.

    Parameters
    ----------
    params : DcParameters
        The grid's parameters (nominal voltage V*, droops, resistances, bus ids).
    traj : Trajectory
        The run; ``t`` its times (s), ``last`` its last row.
    value_names : list of str
        The DERs' voltage columns ``v_<i>`` (V).
    mean_value : ndarray
        The mean DER voltage of each row (V).

    Returns
    -------
    dict
        ``final_voltage_dev`` and ``final_bus_voltage_dev`` (fractions of V*), ``final_mean_voltage_v`` and
        ``voltage_nadir_v`` (V, after t = 0), ``droop_to_resistance`` (n_i / r_i per DER).
    """
    nominal = params.voltage
    value_index = traj.index(value_names)
    bus = last[traj.index([f"vbus_{b}" for b in params.bus_ids])]
    after0 = t > 0
    return {
        "final_voltage_dev": float(abs(np.nanmean(last[value_index]) - nominal) / nominal),
        "final_bus_voltage_dev": float(np.max(np.abs(bus - nominal)) / nominal),
        "final_mean_voltage_v": float(np.nanmean(last[value_index])),
        "voltage_nadir_v": float(np.nanmin(mean_value[after0])) if np.isfinite(mean_value[after0]).any()
        else float("nan"),
        "droop_to_resistance": {str(i): params.droop[i] / params.resistance[i] for i in params.ids},
    }


def compute(scenario, columns: dict) -> dict:
    """The metrics of a run of ``scenario``: phase metrics (rad) or grid metrics; {} for other kinds."""
    if scenario.model == "phase":
        return phase_metrics(scenario.spec.ids, columns, scenario.spec.target_phase, scenario.spec.edges)
    if scenario.model in ("ac", "dc"):
        return grid_metrics(scenario, columns, scenario.model == "ac")
    return {}
