"""Attacks on intercepted channel traffic, as a physical eavesdropper must make them.

Eve holds copies of qubits (the twins of each intercepted packet). Each copy
can be measured once, projectively, along one axis: :func:`measure_copies`
samples the +-1 outcome from the copy's state; that is the only place a
density matrix is used. The attackers see only (axis, outcome) pairs:

* ``paper``: every copy in sigma_x, phi = arccos(<x>) -- the attack the paper defeats;
* ``tomographic``: the first twin of each packet in sigma_x, the second in sigma_y,
  phi = atan2(<y>, <x>) -- random theta only shrinks both by E[sin theta] = 2/pi;
* ``tracking``: ``tomographic`` over a sliding window, following a phi that moves;
* ``difference``: correlations between two links at the same steps, which give
  phi_i - phi_j even when every phase carries a common secret key.

Errors are scored against the true phase each packet was prepared from (from
the run's telemetry), never seen by the attackers.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..metrics import wrap_angle

ATTACKERS = ("paper", "tomographic", "tracking", "difference")


@dataclass
class LinkTraffic:
    """What Eve intercepted on one directed link.

    Attributes
    ----------
    link : str
        Topic or ``i>j`` name.
    steps : numpy.ndarray
        Step of each packet.
    copies : numpy.ndarray
        (packets, 2, 2, 2) complex: the two twins of each packet.
    truth : numpy.ndarray
        True phase (rad) each packet was prepared from, for scoring only.
    """

    link: str
    steps: np.ndarray
    copies: np.ndarray
    truth: np.ndarray


def measure_copies(states: np.ndarray, axes: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """One projective measurement per copy: +1/-1 outcomes along ``axes`` (0 = x, 1 = y, 2 = z).

    Parameters
    ----------
    states : numpy.ndarray
        (n, 2, 2) density matrices of the copies.
    axes : numpy.ndarray
        (n,) axis of each measurement.
    """
    bloch = np.stack([2 * states[:, 1, 0].real, 2 * states[:, 1, 0].imag,
                      (states[:, 0, 0] - states[:, 1, 1]).real])
    expectation = bloch[axes, np.arange(len(axes))]
    return np.where(rng.random(len(axes)) < 0.5 * (1 + expectation), 1.0, -1.0)


def circular_mean(angles: np.ndarray) -> float:
    """Mean direction (rad, in (-pi, pi]) of ``angles`` (rad): atan2 of the mean sine and mean cosine."""
    return float(np.arctan2(np.mean(np.sin(angles)), np.mean(np.cos(angles))))


def estimate_paper(axes, outcomes) -> float:
    """The paper's attacker: arccos of the mean sigma_x outcome (rad, in [0, pi]); NaN without sigma_x outcomes.

    Parameters
    ----------
    axes : ndarray of int
        Axis of each measured copy (0 = sigma_x, 1 = sigma_y).
    outcomes : ndarray of float
        The +-1 outcome of each copy.
    """
    x = outcomes[axes == 0]
    return float(np.arccos(np.clip(x.mean(), -1, 1))) if len(x) else math.nan


def estimate_tomographic(axes, outcomes) -> float:
    """The two-axis attacker: atan2 of the mean sigma_y and sigma_x outcomes (rad); NaN unless both axes were used.

    ``axes`` and ``outcomes`` as for ``estimate_paper``.
    """
    x, y = outcomes[axes == 0], outcomes[axes == 1]
    return float(np.arctan2(y.mean(), x.mean())) if len(x) and len(y) else math.nan


def _plan(attacker: str, n_packets: int) -> np.ndarray:
    """Axis of each copy, packet by packet (two twins each)."""
    if attacker == "paper":
        return np.zeros(2 * n_packets, dtype=int)
    return np.tile([0, 1], n_packets)


def attack_tail(traffic: LinkTraffic, attacker: str, n_copies: int, rng) -> tuple[float, float, int]:
    """(estimate, true circular mean, copies used) from the last ``n_copies`` copies of a link."""
    packets = min(len(traffic.steps), max(1, n_copies // 2))
    states = traffic.copies[-packets:].reshape(-1, 2, 2)
    axes = _plan(attacker, packets)
    outcomes = measure_copies(states, axes, rng)
    estimate = estimate_paper(axes, outcomes) if attacker == "paper" else estimate_tomographic(axes, outcomes)
    return estimate, circular_mean(traffic.truth[-packets:]), 2 * packets


def difference_attack(a: LinkTraffic, b: LinkTraffic, rng) -> tuple[float, float, int]:
    """Estimate phi_a - phi_b from two links' copies of the same steps (rad): what a common key leaves.

    With the first twins in sigma_x and the second in sigma_y on both links,
    E[x_a x_b + y_a y_b] is proportional to cos(phi_a - phi_b) and E[y_a x_b - x_a y_b]
    to sin(phi_a - phi_b), whatever common phase (key) both carry.
    Returns (estimate, true circular mean of the difference, packet pairs used).
    """
    common = np.intersect1d(a.steps, b.steps)
    ia, ib = np.searchsorted(a.steps, common), np.searchsorted(b.steps, common)
    n = len(common)
    axes = _plan("tomographic", n)
    oa = measure_copies(a.copies[ia].reshape(-1, 2, 2), axes, rng).reshape(n, 2)
    ob = measure_copies(b.copies[ib].reshape(-1, 2, 2), axes, rng).reshape(n, 2)
    c = np.mean(oa[:, 0] * ob[:, 0] + oa[:, 1] * ob[:, 1])
    s_ = np.mean(oa[:, 1] * ob[:, 0] - oa[:, 0] * ob[:, 1])
    return float(np.arctan2(s_, c)), circular_mean(a.truth[ia] - b.truth[ib]), n


def track(traffic: LinkTraffic, window_copies: int, rng) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Sliding-window tomography: (step, estimate, truth) at the centre of each window (rad)."""
    n = len(traffic.steps)
    states = traffic.copies.reshape(-1, 2, 2)
    axes = _plan("tomographic", n)
    outcomes = measure_copies(states, axes, rng)  # each copy measured once, reused by every window it is in
    w = max(1, window_copies // 2)
    steps, est, truth = [], [], []
    x = np.where(axes == 0, outcomes, 0.0).reshape(n, 2).sum(axis=1)
    y = np.where(axes == 1, outcomes, 0.0).reshape(n, 2).sum(axis=1)
    cx, cy = np.concatenate([[0], np.cumsum(x)]), np.concatenate([[0], np.cumsum(y)])
    for end in range(w, n + 1, max(1, w // 4)):
        start = end - w
        est.append(math.atan2(cy[end] - cy[start], cx[end] - cx[start]))
        truth.append(circular_mean(traffic.truth[start:end]))
        steps.append(int(traffic.steps[(start + end) // 2]))
    return np.array(steps), np.array(est), np.array(truth)


@dataclass
class AttackReport:
    """Per mode, attacker and link: copies used and absolute error (rad); plus the curves for plots."""

    results: dict = field(default_factory=dict)       # mode -> attacker -> {"copies", "mae_rad", "per_link"}
    scaling: dict = field(default_factory=dict)       # mode -> attacker -> (copies list, mae list)
    tracking: dict = field(default_factory=dict)      # mode -> (link, steps, estimate, truth)
    classical: dict = field(default_factory=dict)     # mode -> {"packets", "mae"} for DAPI

    def summary(self) -> dict:
        """``{"modes": {MODE: {ATTACKER: {"copies": N, "mae_rad": x}}}}``, as ``attack.json`` holds it."""
        modes = {}
        for mode, attackers in self.results.items():
            modes[mode] = {a: {"copies": r["copies"], "mae_rad": r["mae_rad"]} for a, r in attackers.items()}
        for mode, r in self.classical.items():
            modes[mode] = {a: {"copies": r["packets"], "mae_rad": r["mae"]} for a in ("paper", "tomographic",
                                                                                      "tracking")}
            modes[mode]["read"] = {"copies": r["packets"], "mae_rad": r["mae"]}
        return {"modes": modes}

    def markdown(self) -> str:
        """The verdict table: mode x attacker -> copies per link, mean absolute phase error (rad), verdict."""
        lines = ["| mode | attacker | copies per link | mean abs. phase error (rad) | verdict |",
                 "|---|---|---|---|---|"]
        for mode, attackers in self.summary()["modes"].items():
            for attacker, r in attackers.items():
                if mode in self.classical:
                    verdict = "read in the clear (error in the value's unit)"
                else:
                    what = "phi_i - phi_j" if attacker == "difference" else "phi"
                    verdict = (f"{what} recovered" if r["mae_rad"] < 0.1 else
                               ("off" if r["mae_rad"] < 1.0 else f"{what} hidden"))
                lines.append(f"| {mode} | {attacker} | {r['copies']} | {r['mae_rad']:.3g} | {verdict} |")
        return "\n".join(lines) + "\n"


def run_attacks(mode: str, links: list[LinkTraffic], n_copies: int = 2000, window_copies: int = 200,
                seed: int = 0, report: AttackReport | None = None, repeats: int = 20) -> AttackReport:
    """Every attacker on every link of one recording; adds to ``report``.

    Parameters
    ----------
    mode : str
        Controller mode of the recording (qsdc, qdc, qsdc-keyed).
    links : list of LinkTraffic
    n_copies : int
        Copies per link for the headline numbers (the last ones: the converged part).
    window_copies : int
        Window of the tracking attacker.
    repeats : int
        Independent measurement experiments on each link's copies (each copy is
        measured once per experiment); the mean absolute error is over links and repeats.
    """
    report = report or AttackReport()
    rng = np.random.default_rng([seed, 4242])
    out = {}
    for attacker in ("paper", "tomographic"):
        errors, used = [], []
        for traffic in links:
            link_errors = []
            for _ in range(repeats):
                est, truth, copies = attack_tail(traffic, attacker, n_copies, rng)
                link_errors.append(abs(float(wrap_angle(est - truth))))
            errors.append(float(np.mean(link_errors)))
            used.append(copies)
        out[attacker] = {"copies": int(min(used)), "mae_rad": float(np.mean(errors)),
                         "per_link": dict(zip((t.link for t in links), errors, strict=True))}
    track_errors = []
    for k, traffic in enumerate(links):
        track_steps, track_est, track_truth = track(traffic, window_copies, rng)
        track_errors.append(float(np.mean(np.abs(wrap_angle(track_est - track_truth)))))
        if k == 0:
            report.tracking[mode] = (traffic.link, track_steps, track_est, track_truth)
    out["tracking"] = {"copies": window_copies, "mae_rad": float(np.mean(track_errors)),
                       "per_link": dict(zip((t.link for t in links), track_errors, strict=True))}
    pairs = [(x, y) for k, x in enumerate(links) for y in links[k + 1:]
             if x.link.split(">")[0] != y.link.split(">")[0]][:10]
    if pairs:
        diffs, used = [], []
        for x, y in pairs:
            est, truth, n = difference_attack(x, y, rng)
            diffs.append(abs(float(wrap_angle(est - truth))))
            used.append(n)
        out["difference"] = {"copies": int(2 * min(used)), "mae_rad": float(np.mean(diffs)),
                             "per_link": {f"{x.link} - {y.link}": d for (x, y), d in zip(pairs, diffs, strict=True)}}
    report.results[mode] = out
    max_copies = 2 * min(len(t.steps) for t in links)
    grid = sorted({int(c) for c in np.logspace(1, math.log10(max_copies), 12)})
    report.scaling[mode] = {}
    for attacker in ("paper", "tomographic"):
        maes = []
        for n in grid:
            errs = [abs(float(wrap_angle(e - t))) for traffic in links for _ in range(5)
                    for e, t, _c in [attack_tail(traffic, attacker, n, rng)]]
            maes.append(float(np.mean(errs)))
        report.scaling[mode][attacker] = (grid, maes)
    return report


def write_attack_report(report: AttackReport, outdir, notes=()) -> list:
    """Write ``attack.json`` (modes, notes, per-link errors), ``attack.md`` and the attack plots into ``outdir``."""
    from ..plots.attack import plot_attack

    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    js, md = outdir / "attack.json", outdir / "attack.md"
    js.write_text(json.dumps({**report.summary(), "notes": list(notes),
                              "per_link": {m: {a: r["per_link"] for a, r in att.items()}
                                           for m, att in report.results.items()}}, indent=2) + "\n")
    md.write_text(report.markdown() + ("\n" + "\n".join(f"- {n}" for n in notes) + "\n" if notes else ""))
    return [js, md, *plot_attack(report, outdir)]
