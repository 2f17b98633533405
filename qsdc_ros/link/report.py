"""What each link profile gives at each fiber length: key rates, and what one QSDC link needs (``qsdc link``).

Per profile and distance: the transmittance, the QBER at the optimal signal intensity, the
asymptotic decoy-state key rate (infinite decoys, signal optimised) and the finite-key rate
at the profile's block size (Lim et al. 2014, its protocol parameters or optimised), the time
one block takes to fill, and for QSDC's data copies (one photon each, two per pair, one pair
per link and step, repeated per shot) the copies per step that arrive and the photons per
second the link must carry. Per profile, the longest fiber with a positive key rate.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping, Sequence
from dataclasses import asdict, dataclass
from pathlib import Path

from ..schema.settings import AUTO
from .arrivals import copy_arrival
from .attempts import MISS_TARGET, model_attempts
from .keyrate import asymptotic_max_distance, optimal_signal
from .profiles import LinkProfile, load_profiles

#: the fiber lengths of the default table (km)
DISTANCES_KM = (1.0, 5.0, 10.0, 25.0, 50.0, 100.0, 150.0)


@dataclass(frozen=True)
class LinkRow:
    """One profile at one fiber length.

    Attributes
    ----------
    profile : str
    length_km : float
        Fiber length (km).
    transmittance : float
        eta, probability that a photon sent is detected (dimensionless).
    qber : float
        Error rate of the signal at its optimal intensity (dimensionless).
    mu : float
        That intensity (photons per pulse).
    asymptotic_bps : float
        Asymptotic secret key rate (bit/s).
    finite_bps : float
        Finite-key rate at the block size (bit/s).
    block_pulses : float
        N, pulses per block.
    block_time_s : float
        Time to fill one block (s); inf when no pulse is ever detected.
    copies_per_step : float
        Of the two copies a QSDC pair sends per link and step (per shot), how many are heralded (dimensionless).
    photons_per_s : float
        Single photons per second one QSDC link sends at the control step (1/s).
    attempts : int
        Preparations of each copy per step (the report's number, or what ``auto`` chose at this length).
    """

    profile: str
    length_km: float
    transmittance: float
    qber: float
    mu: float
    asymptotic_bps: float
    finite_bps: float
    block_pulses: float
    block_time_s: float
    copies_per_step: float
    photons_per_s: float
    attempts: int = 1


@dataclass(frozen=True)
class LinkReach:
    """The longest fiber (km) with a positive key rate of one profile: asymptotic and finite-key."""

    profile: str
    asymptotic_km: float
    finite_km: float


@dataclass
class LinkReport:
    """The rows of ``qsdc link`` and each profile's reach; prints as a table, plots itself, writes JSON.

    Attributes
    ----------
    rows : list of LinkRow
    reach : list of LinkReach
    dt : float
        The QSDC control step the photon rates are for (s).
    shots : int
        Repetitions per step (0: one, exact expectations need a single copy per step in principle).
    optimised : bool
        Whether the finite-key parameters were optimised per length.
    attempts : int or "auto"
        Preparations of each QSDC copy per step (the receiver keeps the first heralded one); ``auto``: per row the
        fewest that miss a step's copy with probability <= ``miss_target`` (the row's ``attempts``).
    miss_target : float
        With ``auto``: that probability (dimensionless).
    """

    rows: list[LinkRow]
    reach: list[LinkReach]
    dt: float
    shots: int
    optimised: bool
    attempts: int | str = 1
    miss_target: float = MISS_TARGET

    def as_dict(self) -> dict:
        """Everything, JSON-ready (inf as the string "inf")."""
        def clean(d: dict) -> dict:
            return {k: ("inf" if isinstance(v, float) and math.isinf(v) else v) for k, v in d.items()}
        return {"dt_s": self.dt, "shots": self.shots, "copy_attempts": self.attempts,
                **({"copy_miss_target": self.miss_target} if self.attempts == AUTO else {}),
                "finite_key_optimised": self.optimised,
                "rows": [clean(asdict(r)) for r in self.rows], "reach": [clean(asdict(r)) for r in self.reach]}

    def to_json(self) -> str:
        return json.dumps(self.as_dict(), indent=2)

    def table(self) -> str:
        """The rows and the reach as fixed-width text."""
        auto = self.attempts == AUTO
        head = (f"{'profile':<11} {'km':>6} {'eta':>9} {'QBER':>6} {'mu':>5} {'key bit/s':>10} "
                f"{'finite bit/s':>12} {'block':>9} {'copies/step':>11} {'photons/s':>9}"
                + (f" {'attempts':>10}" if auto else ""))
        lines = [head, "-" * len(head)]
        for r in self.rows:
            block = "never" if math.isinf(r.block_time_s) else _duration(r.block_time_s)
            lines.append(f"{r.profile:<11} {r.length_km:>6g} {r.transmittance:>9.3g} {100 * r.qber:>5.2f}% "
                         f"{r.mu:>5.2f} {r.asymptotic_bps:>10.3g} {r.finite_bps:>12.3g} {block:>9} "
                         f"{r.copies_per_step:>11.3g} {r.photons_per_s:>9.3g}" + (f" {r.attempts:>10}" if auto else ""))
        lines += ["", "longest fiber with a key: " + "; ".join(
            f"{r.profile} {r.asymptotic_km:.1f} km (finite-key {r.finite_km:.1f} km)" for r in self.reach)]
        lines.append(f"QSDC: 2 copies per pair, 1 pair per link and step of {1000 * self.dt:g} ms"
                     + (f", {self.shots} shots" if self.shots else "")
                     + (f", each copy prepared as often as misses it with probability <= {self.miss_target:g} "
                        "(attempts)" if auto else f", each copy prepared {self.attempts} times"
                        if isinstance(self.attempts, int) and self.attempts > 1 else "")
                     + "; block = time to fill one finite-key "
                     "block" + (" (protocol parameters optimised per length)" if self.optimised else ""))
        return "\n".join(lines)

    def plot(self, path: Path | str) -> Path:
        """Key rate against fiber length per profile (log scale), asymptotic and finite-key; PNG at ``path``."""
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(figsize=(7, 4.5))
        for k, name in enumerate(dict.fromkeys(r.profile for r in self.rows)):
            rows = [r for r in self.rows if r.profile == name]
            km = [r.length_km for r in rows]
            color = f"C{k}"
            ax.plot(km, [r.asymptotic_bps or math.nan for r in rows], "-o", color=color, label=f"{name} asymptotic")
            ax.plot(km, [r.finite_bps or math.nan for r in rows], "--s", color=color, label=f"{name} finite-key")
        ax.set_yscale("log")
        ax.set_xlabel("fiber length (km)")
        ax.set_ylabel("secret key rate (bit/s)")
        ax.set_title("Decoy-state BB84 key rate per link")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
        fig.tight_layout()
        path = Path(path)
        fig.savefig(path, dpi=120)
        plt.close(fig)
        return path


def _duration(seconds: float) -> str:
    for unit, size in (("h", 3600.0), ("min", 60.0), ("s", 1.0), ("ms", 1e-3)):
        if seconds >= size:
            return f"{seconds / size:.3g} {unit}"
    return f"{seconds * 1e6:.3g} us"


def link_row(profile: LinkProfile, length_km: float, dt: float, shots: int, optimised: bool,
             attempts: int | str = 1, miss_target: float = MISS_TARGET) -> LinkRow:
    """One row of the report: ``profile`` over ``length_km`` (km) for QSDC at step ``dt`` (s) with ``shots`` and
    ``attempts`` preparations of each copy per step (``auto``: the fewest that meet ``miss_target``)."""
    model = profile.at(length_km)
    if not isinstance(attempts, int):  # auto
        attempts = model_attempts(model, miss_target)
    best = optimal_signal(model)
    finite = profile.finite_key(length_km, optimised)
    copies = max(1, shots)
    return LinkRow(profile.name, float(length_km), model.transmittance, model.qber(best.mu), best.mu,
                   best.per_second, finite.per_second, finite.pulses, finite.block_time_s,
                   2.0 * copy_arrival(model, attempts).probability, 2.0 * copies * attempts / dt, attempts)


def link_report(profiles: Sequence[str] | None = None, distances_km: Sequence[float] = DISTANCES_KM,
                dt: float = 0.01, shots: int = 0, optimised: bool = False, attempts: int | str = 1,
                miss_target: float = MISS_TARGET, epsilon: Mapping[str, float] | None = None) -> LinkReport:
    """The report for ``profiles`` (every profile but ``ideal`` when omitted) at ``distances_km`` (km), each copy
    prepared ``attempts`` times a step (``auto``: per row the fewest that meet ``miss_target``); ``epsilon``
    (``eps_sec``, ``eps_cor``) sets the finite-key bound's parameters of every profile.

    Raises
    ------
    KeyError
        For a profile that does not exist (the message lists those that do).
    """
    every = {n: p.with_epsilon(**(epsilon or {})) for n, p in load_profiles().items()}
    names = [n for n in every if n != "ideal"] if profiles is None else list(profiles)
    unknown = [n for n in names if n not in every]
    if unknown:
        raise KeyError(f"no link profile {unknown[0]!r}; the profiles are {', '.join(every)}")
    rows = [link_row(every[n], km, dt, shots, optimised, attempts, miss_target) for n in names for km in distances_km]
    reach = [LinkReach(n, asymptotic_max_distance(every[n].model), every[n].finite_max_distance(optimised))
             for n in names]
    return LinkReport(rows, reach, dt, shots, optimised, attempts, miss_target)
