"""Several controllers on one scenario with one seed: an overlay plot and a metrics table."""

from __future__ import annotations

import json
from pathlib import Path

from ..scenario.loader import Scenario
from .factory import UnsupportedController, check_controller
from .inproc import run_inproc

#: the metrics shown side by side, per scenario kind
TABLE_METRICS = {
    "ac": ["final_freq_dev_hz", "final_sharing_spread", "freq_nadir_hz", "restore_time_s"],
    "dc": ["final_voltage_dev", "final_bus_voltage_dev", "final_sharing_spread", "voltage_nadir_v", "restore_time_s"],
    "phase": ["final_phase_error", "final_phase_spread"],
}


def _cell(value) -> str:
    if value is None:
        return "not restored"
    if isinstance(value, list):
        return ", ".join(_cell(v) for v in value)
    if isinstance(value, float):
        return f"{value:.4g}"
    return str(value)


class Comparison:
    """Runs of one scenario under several controllers."""

    def __init__(self, scenario: Scenario, results: dict):
        self.scenario, self.results = scenario, results

    def table(self) -> dict:
        """{metric: {controller: value}} for the kind's headline metrics."""
        names = TABLE_METRICS.get(self.scenario.model, [])
        return {m: {c: r.metrics.get(m) for c, r in self.results.items()} for m in names}

    def markdown(self) -> str:
        """The table as markdown: one row per headline metric, one column per controller."""
        controllers = list(self.results)
        lines = [f"| metric | {' | '.join(c.upper() for c in controllers)} |",
                 "|---|" + "---|" * len(controllers)]
        for metric, row in self.table().items():
            lines.append(f"| {metric} | " + " | ".join(_cell(row[c]) for c in controllers) + " |")
        return "\n".join(lines) + "\n"

    def write(self, outdir: Path) -> list[Path]:
        """Write ``comparison.md``, ``comparison.json`` and each controller's run (``outdir/<controller>/``);
        the paths."""
        outdir = Path(outdir)
        outdir.mkdir(parents=True, exist_ok=True)
        md, js = outdir / "comparison.md", outdir / "comparison.json"
        header = f"{self.scenario.name}, seed {self.scenario.settings.seed}: {self.scenario.title}\n\n"
        md.write_text(header + self.markdown())
        js.write_text(json.dumps({"scenario": self.scenario.name, "seed": self.scenario.settings.seed,
                                  "metrics": self.table(),
                                  "full_metrics": {c: r.metrics for c, r in self.results.items()}}, indent=2) + "\n")
        paths = [md, js]
        for name, result in self.results.items():
            paths += result.write(outdir / name)
        return paths

    def plot(self, outdir: Path) -> list[Path]:
        """``comparison.png``: the controllers' trajectories overlaid (microgrid scenarios only); the paths."""
        from ..plots.grid import plot_comparison

        if self.scenario.model not in ("ac", "dc"):
            return []
        return [plot_comparison(self.results, Path(outdir) / "comparison.png")]


def compare(scenario: Scenario, controllers: list[str], progress_factory=None) -> Comparison:
    """Run ``scenario`` once per controller (same seed) and collect the results."""
    if scenario.kind == "eve":
        raise UnsupportedController(f"{scenario.name} is not time-stepped; run it with `qsdc run {scenario.name}`")
    for c in controllers:
        check_controller(scenario, c)
    results = {}
    for c in controllers:
        progress = progress_factory(c) if progress_factory else None
        results[c] = run_inproc(scenario, c, progress)
    return Comparison(scenario, results)
