"""How far QSDC can go: a microgrid scenario run over physical links of growing length (``qsdc link --reach``).

Each row is one in-process run of the scenario with every communication link given one
hardware profile and one fiber length (settings ``link`` and ``fiber_km``), with exact
expectations or with shots, checked against the paper's criteria: the final frequency
deviation (AC) or voltage deviation (DC, as a fraction of the nominal voltage), the final sharing spread, and a
restore time after every event. The longest fiber at which every criterion holds is the profile's
reach for that scenario.
"""

from __future__ import annotations

import json
import math
import warnings
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path

from ..link.scenario_links import scenario_attempts
from ..scenario.loader import SettingWithoutEffect, load_scenario
from .inproc import run_inproc

#: the criteria of a microgrid run (the demo's goals): final deviation (AC: Hz; DC: a fraction of the nominal
#: voltage) and sharing spread
FINAL_DEVIATION = {"ac": ("final_freq_dev_hz", 0.01, "Hz"), "dc": ("final_voltage_dev", 0.01, "of nominal")}
SHARING_SPREAD = 0.01


@dataclass(frozen=True)
class ReachRow:
    """One run: ``profile`` over ``fiber_km`` (km) with ``shots`` (0: exact expectations) and ``attempts``
    preparations of each copy per step (a number, or ``auto``).

    Attributes
    ----------
    final_deviation : float
        Final frequency deviation (Hz) or voltage deviation (fraction of the nominal voltage).
    sharing_spread : float
        Final sharing spread (dimensionless).
    restore_s : list of float or None
        Restore time after each event (s); None where the deviation never came back into the band.
    silent_steps : int
        Steps in which some neighbour's copies all failed to arrive (with shots), over every link.
    met : bool
        Every criterion held.
    wall_s : float
        Wall-clock time of the run (s).
    attempts_chosen : list of int
        With ``attempts = auto``: the fewest and the most attempts it chose over the links ([] with a number).
    """

    profile: str
    fiber_km: float
    shots: int
    attempts: int | str
    final_deviation: float
    sharing_spread: float
    restore_s: list
    silent_steps: int
    met: bool
    wall_s: float
    attempts_chosen: list = field(default_factory=list)

    @property
    def attempts_shown(self) -> str:
        """``1000``, or ``auto (1827)`` / ``auto (12-41)`` with what auto chose."""
        if not self.attempts_chosen:
            return str(self.attempts)
        low, high = self.attempts_chosen
        return f"{self.attempts} ({low})" if low == high else f"{self.attempts} ({low}-{high})"


@dataclass
class ReachStudy:
    """The rows of a reach study; prints as markdown, plots itself, writes JSON."""

    scenario: str
    controller: str
    rows: list[ReachRow]
    deviation_unit: str

    def longest(self, profile: str, shots: int, attempts: int | str = 1) -> float | None:
        """The longest fiber (km) of the study at which ``profile`` with ``shots`` and ``attempts`` met every
        criterion at that length and every shorter one; None when it failed already at the shortest."""
        best = None
        for row in sorted((r for r in self.rows if (r.profile, r.shots, r.attempts) == (profile, shots, attempts)),
                          key=lambda r: r.fiber_km):
            if not row.met:
                break
            best = row.fiber_km
        return best

    def markdown(self) -> str:
        unit = self.deviation_unit
        lines = [f"| profile | fiber (km) | shots | attempts | final deviation ({unit}) | sharing spread | "
                 f"restore (s) | silent steps | criteria |", "|---|---|---|---|---|---|---|---|---|"]
        for r in self.rows:
            restore = ", ".join("never" if x is None else f"{x:.2f}" for x in r.restore_s)
            lines.append(f"| {r.profile} | {r.fiber_km:g} | {r.shots or 'exact'} | {r.attempts_shown} | "
                         f"{r.final_deviation:.2e} | "
                         f"{r.sharing_spread:.2e} | {restore} | {r.silent_steps} | {'met' if r.met else 'not met'} |")
        lines.append("")
        for profile, shots, attempts in dict.fromkeys((r.profile, r.shots, r.attempts) for r in self.rows):
            km = self.longest(profile, shots, attempts)
            lines.append(f"- {profile}, {'exact expectations' if not shots else f'{shots} shots'}, "
                         f"{attempts} attempt{'s' if attempts != 1 else ''} per copy: "
                         + ("criteria not met at the shortest fiber" if km is None
                            else f"criteria met up to {km:g} km"))
        return "\n".join(lines)

    def as_dict(self) -> dict:
        return {"scenario": self.scenario, "controller": self.controller, "deviation_unit": self.deviation_unit,
                "rows": [asdict(r) for r in self.rows]}

    def write(self, outdir: Path | str) -> list[Path]:
        outdir = Path(outdir)
        outdir.mkdir(parents=True, exist_ok=True)
        paths = [outdir / "reach.json", outdir / "reach.md"]
        paths[0].write_text(json.dumps(self.as_dict(), indent=2))
        paths[1].write_text(self.markdown() + "\n")
        return paths

    def plot(self, outdir: Path | str) -> Path:
        """Final deviation and sharing spread against fiber length, per profile and shots; ``reach.png``."""
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, axes = plt.subplots(1, 2, figsize=(10, 4))
        for k, key in enumerate(dict.fromkeys((r.profile, r.shots, r.attempts) for r in self.rows)):
            rows = sorted((r for r in self.rows if (r.profile, r.shots, r.attempts) == key), key=lambda r: r.fiber_km)
            profile, shots, attempts = key
            label = f"{profile}, {'exact' if not shots else f'{shots} shots'}, {attempts} attempt(s)"
            km = [r.fiber_km for r in rows]
            axes[0].plot(km, [r.final_deviation for r in rows], "-o", color=f"C{k}", label=label)
            axes[1].plot(km, [r.sharing_spread for r in rows], "-o", color=f"C{k}", label=label)
        _key, goal, unit = FINAL_DEVIATION["ac" if self.deviation_unit == "Hz" else "dc"]
        axes[0].axhline(goal, color="k", ls=":", label="criterion")
        axes[1].axhline(SHARING_SPREAD, color="k", ls=":", label="criterion")
        axes[0].set_ylabel(f"final deviation ({unit})")
        axes[1].set_ylabel("final sharing spread")
        for ax in axes:
            ax.set_yscale("log")
            ax.set_xlabel("fiber length per link (km)")
            ax.grid(True, which="both", alpha=0.3)
        axes[0].legend(fontsize=8)
        fig.suptitle(f"{self.scenario} with {self.controller} over physical links")
        fig.tight_layout()
        outdir = Path(outdir)
        outdir.mkdir(parents=True, exist_ok=True)
        path = outdir / "reach.png"
        fig.savefig(path, dpi=120)
        plt.close(fig)
        return path


def reach_row(scenario_name: str, controller: str, profile: str, fiber_km: float, shots: int,
              attempts: int | str = 1, overrides: dict | None = None) -> ReachRow:
    """One run of the study (in process) and its verdict; ``attempts`` a number or ``auto`` (the overrides'
    ``copy_miss_target`` its target)."""
    settings = {**(overrides or {}), "link": profile, "fiber_km": str(fiber_km), "shots": str(shots),
                "copy_attempts": str(attempts)}
    with warnings.catch_warnings():  # the study sets these itself: the ideal profile's row is the same at any length
        warnings.simplefilter("ignore", SettingWithoutEffect)
        scenario = load_scenario(scenario_name, settings)
    if scenario.model not in FINAL_DEVIATION:
        raise ValueError(f"{scenario_name} is not a microgrid scenario (kind {scenario.kind}): no grid criteria")
    result = run_inproc(scenario, controller)
    key, goal, _unit = FINAL_DEVIATION[scenario.model]
    m = result.metrics
    deviation, spread, restore = float(m[key]), float(m["final_sharing_spread"]), list(m["restore_time_s"])
    met = deviation < goal and spread < SHARING_SPREAD and all(r is not None for r in restore) \
        and math.isfinite(deviation) and math.isfinite(spread)
    chosen = scenario_attempts(scenario.run_settings, scenario.communication_edges, scenario.link_lengths)
    counts = sorted(chosen.per_link.values()) if chosen is not None else []
    return ReachRow(profile, float(fiber_km), int(shots), attempts if chosen is not None else int(attempts),
                    deviation, spread, restore, sum(result.silent_copies.values()), met, result.wall_s,
                    [counts[0], counts[-1]] if counts else [])


def reach_study(scenario_name: str = "ac-step-load", controller: str = "qsdc",
                profiles: Sequence[str] = ("ghz-ingaas", "snspd-ull"),
                distances_km: Sequence[float] = (0.0, 10.0, 25.0, 50.0, 100.0, 150.0),
                shots: Sequence[int] = (0,), attempts: Sequence[int | str] = (1,), overrides: dict | None = None,
                progress: Callable[[int, int], None] | None = None) -> ReachStudy:
    """Run ``scenario_name`` with ``controller`` over every profile, shot count, attempt count (or ``auto``) and
    fiber length (km)."""
    grid = [(p, km, n, a) for p in profiles for n in shots for a in attempts for km in distances_km]
    rows = []
    for k, (profile, km, n, a) in enumerate(grid):
        rows.append(reach_row(scenario_name, controller, profile, km, n, a, overrides))
        if progress is not None:
            progress(k + 1, len(grid))
    model = load_scenario(scenario_name).model
    return ReachStudy(scenario_name, controller, rows, FINAL_DEVIATION.get(model, ("", 0, ""))[2])
