"""The paper's single-qubit eavesdropping experiment, with a second attacker.

Eve intercepts copies of a qubit that encodes a phase phi and measures each copy
once in the X, Y or Z basis (the paper's circuits 2, 3 and 1). Two attackers:

* ``paper``: phi = arccos(<X>), the attack the paper defeats. With a fresh random
  theta per copy, <X> = E[sin theta] cos phi = (2/pi) cos phi, so arccos misses.
* ``two_axis``: phi = atan2(<Y>, <X>), which is blind to the common factor
  E[sin theta] = 2/pi and recovers phi with error ~ 1/sqrt(N): the random theta
  does not hide phi.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ..metrics import wrap_angle

FAMILIES = ("equator", "random_theta")


def sample_axis(phase: float, family: str, axis: str, shots: int, rng: np.random.Generator) -> np.ndarray:
    """Outcomes (+1/-1) of measuring ``shots`` fresh copies in one basis.

    Parameters
    ----------
    phase : float
        Encoded phase phi (rad).
    family : {"equator", "random_theta"}
        theta = pi/2 for every copy (QDC), or a fresh uniform theta in (0, pi) per copy (QSDC).
    axis : {"x", "y", "z"}
    shots : int
        Number of copies, each measured once.
    """
    theta = np.full(shots, 0.5 * np.pi) if family == "equator" else rng.uniform(0.0, np.pi, shots)
    bloch = {"x": np.sin(theta) * np.cos(phase), "y": np.sin(theta) * np.sin(phase), "z": np.cos(theta)}[axis]
    return np.where(rng.random(shots) < 0.5 * (1.0 + bloch), 1.0, -1.0)


def estimate(phase: float, family: str, shots: int, rng: np.random.Generator) -> dict:
    """One experiment: X, Y, Z estimates from ``shots`` copies each, and both attackers' phi (rad)."""
    x, y, z = (float(sample_axis(phase, family, a, shots, rng).mean()) for a in "xyz")
    paper = float(np.arccos(np.clip(x, -1, 1)))
    two_axis = float(np.arctan2(y, x))
    return {"x": x, "y": y, "z": z, "paper_phi": paper, "paper_error": float(abs(wrap_angle(paper - phase))),
            "two_axis_phi": two_axis, "two_axis_error": float(abs(wrap_angle(two_axis - phase)))}


@dataclass
class EveResult:
    """Both state families: one 2000-shot experiment each, error statistics, error vs copies."""

    phase: float
    shots: int
    trials: int
    seed: int
    experiments: dict
    statistics: dict
    scaling: dict

    def metrics(self) -> dict:
        """Per state family: the X, Y, Z estimates and each attacker's phase estimate and error (rad), and the
        theory."""
        out: dict[str, Any] = {"phase": self.phase, "shots": self.shots, "trials": self.trials}
        for family in FAMILIES:
            out[family] = {**self.experiments[family], **self.statistics[family]}
        out["theory"] = {
            "random_theta_mean_x": 2.0 / np.pi * np.cos(self.phase),
            "paper_attacker_limit_phi": float(np.arccos(2.0 / np.pi * np.cos(self.phase))),
        }
        return out

    def summary(self, scenario_name: str = "eve-single-qubit") -> dict:
        """What ``summary.json`` holds for this experiment."""
        return {"scenario": scenario_name, "engine": "inproc", "controller": "qsdc+qdc", "seed": self.seed,
                "dt": None, "t_end": None, "metrics": self.metrics()}

    def write(self, outdir: Path) -> list[Path]:
        """Write ``summary.json`` and ``error_vs_copies.csv`` (mean phase error in rad per copies) into ``outdir``."""
        outdir = Path(outdir)
        outdir.mkdir(parents=True, exist_ok=True)
        summary = outdir / "summary.json"
        summary.write_text(json.dumps(self.summary(), indent=2) + "\n")
        scaling = outdir / "error_vs_copies.csv"
        with open(scaling, "w") as fh:
            fh.write("copies," + ",".join(f"{f}_{a}_mae" for f in FAMILIES for a in ("paper", "two_axis")) + "\n")
            for k, n in enumerate(self.scaling["copies"]):
                vals = [self.scaling[f][a][k] for f in FAMILIES for a in ("paper", "two_axis")]
                fh.write(f"{n}," + ",".join(repr(v) for v in vals) + "\n")
        return [summary, scaling]

    def plot(self, outdir: Path) -> list[Path]:
        """Draw ``eve.png`` into ``outdir``; the paths."""
        from ..plots.eve import plot_eve

        return plot_eve(self, Path(outdir))


def run_eve_experiment(phase: float, shots: int, trials: int, seed: int,
                       copies: tuple[int, ...] = (10, 30, 100, 300, 1000, 3000, 10000, 30000)) -> EveResult:
    """Run the experiment: one seeded ``shots``-copy run per family, plus ``trials`` repeats.

    Parameters
    ----------
    phase : float
        Encoded phase (rad).
    shots : int
        Copies measured per basis (X, Y, Z each) in one experiment.
    trials : int
        Repetitions for the mean and maximum errors.
    seed : int
    copies : tuple of int
        Copy counts of the error-vs-copies curve (``trials`` repeats each).
    """
    if shots < 1 or trials < 1:
        raise ValueError("shots and trials must be >= 1")
    rng = np.random.default_rng([seed, 1000])
    experiments = {f: estimate(phase, f, shots, rng) for f in FAMILIES}
    statistics = {}
    for family in FAMILIES:
        runs = [estimate(phase, family, shots, rng) for _ in range(trials)]
        statistics[family] = {
            f"{a}_mae": float(np.mean([r[f"{a}_error"] for r in runs])) for a in ("paper", "two_axis")}
        statistics[family].update({
            f"{a}_max_error": float(np.max([r[f"{a}_error"] for r in runs])) for a in ("paper", "two_axis")})
    scaling: dict[str, Any] = {"copies": list(copies)}
    for family in FAMILIES:
        scaling[family] = {"paper": [], "two_axis": []}
        for n in copies:
            runs = [estimate(phase, family, n, rng) for _ in range(min(trials, 50))]
            for a in ("paper", "two_axis"):
                scaling[family][a].append(float(np.mean([r[f"{a}_error"] for r in runs])))
    return EveResult(phase, shots, trials, seed, experiments, statistics, scaling)
