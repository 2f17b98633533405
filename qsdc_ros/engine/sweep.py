"""A scenario family run over its sizes (``qsdc sweep``): metrics against size, a table and a plot.

A family is a scenario kind with a size setting (type ``ring_size``): ``phase-ring``
(``nodes``) and ``ac-ring`` (``microgrids``). For phase-ring the sweep tabulates the
measured convergence rate against N next to the Appendix B bound; for ac-ring the
final frequency deviation and the restore time after the load step against M.
"""

from __future__ import annotations

import json
from pathlib import Path

from ..scenario.loader import Scenario, load_scenario
from .factory import check_controller
from .inproc import run_inproc

#: per plant model: (metric key in the row, column title) of the table
COLUMNS = {
    "phase": [("epsilon", "eps (rad)"), ("bound_rate", "Appendix B bound mu (1/s)"),
              ("mean_rate", "measured mean rate (1/s)"), ("slowest_step_rate", "slowest one-step rate (1/s)"),
              ("final_phase_error", "final error (rad)"), ("wall_s", "wall (s)")],
    "ac": [("ders", "DERs"), ("final_freq_dev_hz", "final freq. dev. (Hz)"),
           ("restore_s", "restore time after the step (s)"), ("freq_nadir_dev_hz", "nadir dev. (Hz)"),
           ("final_sharing_spread", "final sharing spread"), ("wall_s", "wall (s)")],
}


def size_setting(scenario: Scenario) -> str:
    """The name of the family's size setting (the one of type ``ring_size``); ValueError for other kinds."""
    name = type(scenario.settings).size_setting()
    if name is None:
        raise ValueError(f"{scenario.name} is not a scenario family: it has no size setting")
    return name


def _row(result, size: int) -> dict:
    m = result.metrics
    row = {"size": size, "ders": len(result.scenario.spec.params.ids if result.scenario.model == "ac"
                                     else result.scenario.spec.ids), "wall_s": result.wall_s}
    if result.scenario.model == "phase":
        row["final_phase_error"] = m["final_phase_error"]
        row.update({k: m["convergence"][k] for k in ("epsilon", "bound_rate", "mean_rate", "slowest_step_rate")})
    else:
        row.update({k: m[k] for k in ("final_freq_dev_hz", "freq_nadir_dev_hz", "final_sharing_spread")})
        steps = [s for s in m["events"] if any(w.startswith("load step") for w in s["events"])]
        row["restore_s"] = steps[0]["restore_s"] if steps else None
    return row


class Sweep:
    """Metrics of one family at several sizes, per controller; it writes and plots itself.

    Attributes
    ----------
    scenario : Scenario
        The family at its file's size.
    setting : str
        The size setting swept (``nodes`` or ``microgrids``).
    rows : dict of str to list of dict
        Per controller, one row per size (see :data:`COLUMNS`).
    """

    def __init__(self, scenario: Scenario, setting: str, rows: dict):
        self.scenario, self.setting, self.rows = scenario, setting, rows

    def markdown(self) -> str:
        """One table per controller: the model's :data:`COLUMNS` against size."""
        out = []
        for controller, rows in self.rows.items():
            cols = COLUMNS[self.scenario.model]
            out.append(f"{self.scenario.name}, {controller.upper()}, {self.setting} = "
                       f"{', '.join(str(r['size']) for r in rows)}\n")
            out.append(f"| {self.setting} | " + " | ".join(title for _, title in cols) + " |")
            out.append("|---|" + "---|" * len(cols))
            for r in rows:
                out.append(f"| {r['size']} | " + " | ".join(_cell(r.get(key)) for key, _ in cols) + " |")
            out.append("")
        return "\n".join(out)

    def write(self, outdir: Path) -> list[Path]:
        """``sweep.json`` and ``sweep.md`` in ``outdir``; the paths."""
        outdir = Path(outdir)
        outdir.mkdir(parents=True, exist_ok=True)
        js, md = outdir / "sweep.json", outdir / "sweep.md"
        js.write_text(json.dumps({"scenario": self.scenario.name, "setting": self.setting,
                                  "seed": self.scenario.settings.seed, "rows": self.rows}, indent=2) + "\n")
        md.write_text(self.markdown())
        return [js, md]

    def plot(self, outdir: Path) -> list[Path]:
        """``sweep.png``: rate against N with the bound (phase), or deviation and restore time against DERs (AC)."""
        from ..plots.sweep import plot_sweep

        return [plot_sweep(self, Path(outdir) / "sweep.png")]


def _cell(value) -> str:
    if value is None:
        return "—"
    if isinstance(value, float):
        return f"{value:.4g}"
    return str(value)


def sweep(scenario_name: str, sizes: list[int], controllers: list[str], overrides: dict | None = None,
          progress=None) -> Sweep:
    """Run the family ``scenario_name`` in process at each size, with each controller.

    Parameters
    ----------
    scenario_name : str
        A family (``phase-ring``, ``ac-ring``) or a .yaml file of one.
    sizes : list of int
        Values of its size setting.
    controllers : list of str
    overrides : dict, optional
        Further ``--set`` values (the size setting is set per run).
    progress : callable, optional
        ``progress(controller, size)`` before each run.
    """
    base = load_scenario(scenario_name, overrides)
    setting = size_setting(base)
    for c in controllers:
        check_controller(base, c)
    rows: dict[str, list[dict]] = {c: [] for c in controllers}
    for size in sizes:
        scenario = load_scenario(scenario_name, {**(overrides or {}), setting: str(size)})
        for c in controllers:
            if progress:
                progress(c, size)
            rows[c].append(_row(run_inproc(scenario, c), size))
    return Sweep(base, setting, rows)
