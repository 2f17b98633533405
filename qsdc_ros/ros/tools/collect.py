"""``qsdc collect``: the output folders of a multi-host run brought into one (no rclpy here).

Every host writes its own share into its output folder: the plant's host the
summary, CSVs and plots, a recorder's host its MCAP file, every host its logs
and the plan it ran. Collected, they are one run folder that ``qsdc plot``,
``qsdc attack`` and ``qsdc replay`` read as if the run had been on one host.
"""

from __future__ import annotations

import filecmp
import shutil
from pathlib import Path

from ...plan import load_plan


def collect(dirs: list[Path], out: Path) -> list[Path]:
    """Copy every file of ``dirs`` into ``out``; returns the files written.

    Raises
    ------
    ValueError
        When a folder has no ``plan.yaml``, the folders come from different runs (run ids), or two
        folders hold different files of the same name.
    """
    run_ids = {}
    for d in dirs:
        if not (d / "plan.yaml").is_file():
            raise ValueError(f"{d} is not a run's output folder (no plan.yaml)")
        run_ids[d] = load_plan(d / "plan.yaml").run_id
    if len(set(run_ids.values())) > 1:
        raise ValueError("the folders come from different runs: " + ", ".join(f"{d} ({r})" for d, r in run_ids.items()))
    out.mkdir(parents=True, exist_ok=True)
    written = []
    for d in dirs:
        for src in sorted(p for p in d.rglob("*") if p.is_file()):
            dst = out / src.relative_to(d)
            if dst.exists():
                if dst.resolve() == src.resolve() or filecmp.cmp(src, dst, shallow=False):
                    continue
                raise ValueError(f"{src} and {dst} differ; the hosts wrote the same file differently")
            dst.parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(src, dst)
            written.append(dst)
    return written
