"""What a link spends in the one-time-pad mode against what its BB84 makes (``qsdc link --consumption``).

A directed link in ``key_mode = otp`` takes a fixed number of pool bits per step
(:class:`~qsdc_ros.otp.layout.OtpLayout`: the phase key, with check pairs the
check decision and state, and the 61-bit pad of the packet's Wegman-Carter tag), so
bits/s = bits per step / dt. A profile sustains it at a fiber length when its
finite-key rate at the profile's block size is at least that; the crossover is the
longest such fiber. The rate is the net one: a block's finite-key length at the
expected counts less the pads of the Wegman-Carter tags of its nine post-processing
messages (:mod:`qsdc_ros.link.block_messages`, :func:`~.supply.tag_cost`; a block
whose key would not pay them gives nothing). Sustaining the rate is not all: the
pre-shared pool must also bridge the first block, which at long fibers takes
minutes to hours (the block column).
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import asdict, dataclass

from ..link.block_messages import block_messages
from ..link.keyrate import max_distance
from ..link.profiles import LinkProfile, load_profiles
from .layout import OtpLayout, copies_per_step
from .supply import tag_cost

#: the fiber lengths of the default table (km)
DISTANCES_KM = (1.0, 10.0, 25.0, 50.0, 100.0, 150.0, 200.0, 250.0, 300.0)


@dataclass(frozen=True)
class Spending:
    """One way of running a link in otp mode: its name, check fraction, shots and the bits it takes."""

    name: str
    check_fraction: float
    shots: int
    bits_per_step: int
    bits_per_s: float


def spending(name: str, check_fraction: float, shots: int, dt: float, attempts: int = 1) -> Spending:
    """Bits per step and per second (dt in s) of one directed link in otp mode."""
    layout = OtpLayout(check_fraction, copies_per_step(shots, attempts))
    return Spending(name, check_fraction, shots, layout.bits, layout.bits / dt)


@dataclass(frozen=True)
class SupplyRow:
    """A profile at one fiber length: its net key rate (bit/s: the finite-key rate less the blocks' tags), the
    finite-key rate before the tags (bit/s), the pool bits one block's tags take (bits), the time between blocks
    (s), and the ratio of the net rate to each spending (>= 1: sustained)."""

    profile: str
    length_km: float
    key_bps: float
    gross_bps: float
    tag_bits: int
    block_s: float
    margins: dict


def net_key_rate(profile: LinkProfile, length_km: float) -> tuple[float, float, int, float]:
    """(net bit/s, finite-key bit/s, tag bits per block, block time in s) of ``profile`` over ``length_km`` km,
    at the expected counts: the net rate is (l - tag bits) / block time, 0 when the tags would eat the key."""
    r = profile.finite_key(length_km)
    f = r.result
    tags = tag_cost(m.bytes for m in block_messages(f.counts, r.params, f.leaked_ec, f.length))[1]
    return max(0, f.length - tags) / r.block_time_s, r.per_second, tags, r.block_time_s


@dataclass
class ConsumptionReport:
    """The spendings, a row per profile and length, and per profile and spending the crossover (km)."""

    dt: float
    spendings: list
    rows: list
    crossover_km: dict

    def table(self) -> str:
        """Markdown: the spendings, then key rate and margin per profile and length, then the crossovers."""
        lines = [f"One directed link in key_mode=otp at dt = {self.dt:g} s:", "",
                 "| spending | check fraction | shots | bits/step | bit/s |", "|---|---|---|---|---|"]
        lines += [f"| {s.name} | {s.check_fraction:g} | {s.shots} | {s.bits_per_step} | {s.bits_per_s:.4g} |"
                  for s in self.spendings]
        names = [s.name for s in self.spendings]
        lines += ["", "| profile | fiber (km) | net key rate (bit/s) | before tags (bit/s) | tags (bits/block) | "
                  "block every (s) | " + " | ".join(f"rate / {n}" for n in names) + " |",
                  "|---|---|---|---|---|---|" + "---|" * len(names)]
        for r in self.rows:
            lines.append(f"| {r.profile} | {r.length_km:g} | {r.key_bps:.4g} | {r.gross_bps:.4g} | {r.tag_bits} | "
                         f"{r.block_s:.3g} | " + " | ".join(f"{r.margins[n]:.3g}" for n in names) + " |")
        lines += ["", "Sustainable up to (km, the net key rate at least the spending):", "",
                  "| profile | " + " | ".join(names) + " |", "|---|" + "---|" * len(names)]
        for profile, by in self.crossover_km.items():
            lines.append(f"| {profile} | " + " | ".join(f"{by[n]:.1f}" for n in names) + " |")
        return "\n".join(lines) + "\n"

    def to_json(self) -> str:
        """The report as JSON (inf written as null)."""
        def clean(value):
            if isinstance(value, float) and not math.isfinite(value):
                return None
            if isinstance(value, dict):
                return {k: clean(v) for k, v in value.items()}
            if isinstance(value, list):
                return [clean(v) for v in value]
            return value
        return json.dumps(clean({"dt": self.dt, "spendings": [asdict(s) for s in self.spendings],
                                 "rows": [asdict(r) for r in self.rows], "crossover_km": self.crossover_km}),
                          indent=2)


def consumption_report(profiles: Sequence[str] | None = None, distances_km: Sequence[float] = DISTANCES_KM,
                       dt: float = 0.01, check_fraction: float = 0.1, shots: int = 1000,
                       attempts: int = 1, epsilon: Mapping[str, float] | None = None) -> ConsumptionReport:
    """Spending in otp mode (without check pairs, with ``check_fraction``, with ``shots``) against each profile's
    net key rate per fiber length (km), and the crossover lengths.

    Parameters
    ----------
    profiles : sequence of str, optional
        Profile names (default: every profile but ``ideal``, whose zero-error channel the finite-key bound
        leaves without a key).
    dt : float
        Control step (s).
    epsilon : mapping, optional
        ``eps_sec`` and ``eps_cor`` of every profile's finite-key bound (dimensionless; the profiles' own when
        omitted).
    """
    known = {n: p.with_epsilon(**(epsilon or {})) for n, p in load_profiles().items()}
    names = list(profiles) if profiles else [n for n in known if n != "ideal"]
    spendings = [spending("no checks", 0.0, 0, dt, attempts), spending(f"checks {check_fraction:g}", check_fraction,
                                                                       0, dt, attempts),
                 spending(f"shots {shots}", 0.0, shots, dt, attempts)]
    rows, crossover = [], {}
    for name in names:
        profile = known[name]

        def rate(km: float, profile=profile) -> float:
            return net_key_rate(profile, km)[0]

        for km in distances_km:
            net, gross, tags, block_s = net_key_rate(profile, km)
            rows.append(SupplyRow(name, float(km), net, gross, tags, block_s,
                                  {s.name: net / s.bits_per_s for s in spendings}))

        def shortfall(need: float, rate: Callable[[float], float] = rate) -> Callable[[float], float]:
            return lambda length_km: rate(length_km) - need

        crossover[name] = {s.name: max_distance(shortfall(s.bits_per_s), high_km=1000.0,
                                                tol_km=0.1) for s in spendings}
    return ConsumptionReport(dt, spendings, rows, crossover)
