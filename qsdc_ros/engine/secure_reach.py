"""The secure reach of a link profile for a microgrid scenario (``qsdc link --reach SCENARIO --secure``).

The longest fiber, one length on every link, at which three constraints hold together:

(a) **criteria**: the run in process (``qsdc-keyed``, ``key_mode = otp``, ``copy_attempts = auto``) meets the
    scenario's criteria (:func:`~.link_reach.reach_row`); its pre-shared pool covers the run
    (``key_pool_bits`` at least the run's steps times a step's bits), so that running dry, which (b) judges,
    does not decide (a);
(b) **sustainable key**: once the pre-shared pool is spent, every link's net key rate covers its spending
    (:mod:`.steady_state`, analytically at the expected counts: a 30 s run on its pre-shared pool does not show
    it);
(c) **ε per hour**: ε extrapolated to an hour of steady state over every link is at most the target, with the
    largest ε_sec of the ladder that meets it (:func:`~.steady_state.choose_epsilon`; the net rate of (b) is the
    one at that ε).

(b) and (c) cost microseconds a length: they are scanned on a grid and bisected at their edges (``continuous``
supply makes (c) fail at *short* fibers, where every link makes far more blocks than it spends and each block's
message tags count, so its window is searched from both ends). (a) costs a run: it is bisected, as a constraint
that holds up to a boundary, from the longest length that meets (b) and (c). Each constraint's own limit is
reported, and the binding one named: the one whose limit is the reach.
"""

from __future__ import annotations

import json
import math
import warnings
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

from ..link.profiles import load_profile
from ..otp.layout import OtpLayout, copies_per_step
from ..otp.wegman_carter import KEY_BITS
from ..scenario.loader import AttemptsCapped, load_scenario
from ..schema.settings import AUTO, RunSettings
from .link_reach import FINAL_DEVIATION, SHARING_SPREAD, ReachRow, reach_row
from .steady_state import EPSILON_PER_HOUR, LinkUse, SecurePoint, choose_epsilon

CRITERIA, SUSTAINABLE, EPSILON = "criteria", "sustainable key", "epsilon per hour"
#: the longest fiber the search tries (km)
MAX_KM = 1000.0
#: grid of the analytic constraints (km) and their tolerance (km); the runs' tolerance: max(1 km, 0.5 %)
STEP_KM, TOL_KM, RUN_TOL_KM, RUN_TOL_REL = 5.0, 0.1, 1.0, 0.005

Check = Callable[[float], bool]


def last_true(ok: Check, low: float, high: float, tol_km: float, rel: float = 0.0) -> float | None:
    """The largest length in [``low``, ``high``] (km) at which ``ok`` holds, for ``ok`` true up to a boundary and
    false beyond, by bisection to within max(``tol_km``, ``rel`` x the length); a length where ``ok`` holds. None
    when ``ok(low)`` fails, ``high`` when ``ok(high)`` holds."""
    if not ok(low):
        return None
    if ok(high):
        return high
    lo, hi = low, high
    while hi - lo > max(tol_km, rel * lo):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if ok(mid) else (lo, mid)
    return lo


def first_true(ok: Check, low: float, high: float, tol_km: float) -> float | None:
    """The smallest length in [``low``, ``high``] (km) at which ``ok`` holds, for ``ok`` false up to a boundary and
    true beyond (to ``tol_km``); None when ``ok(high)`` fails, ``low`` when ``ok(low)`` holds."""
    if not ok(high):
        return None
    if ok(low):
        return low
    lo, hi = low, high
    while hi - lo > tol_km:
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if ok(mid) else (mid, hi)
    return hi


def _grid(low: float, high: float, step: float) -> list[float]:
    n = max(1, math.ceil((high - low) / step))
    return [min(high, low + k * step) for k in range(n + 1)]


def last_true_scan(ok: Check, low: float, high: float, step: float, tol_km: float) -> float | None:
    """The upper edge of the last stretch of [``low``, ``high``] (km) where ``ok`` holds: the grid of ``step`` km
    scanned down from ``high`` to its first point that holds, then bisected up to the grid point above; None when
    no grid point holds."""
    points = _grid(low, high, step)
    for k in range(len(points) - 1, -1, -1):
        if ok(points[k]):
            return points[k] if k == len(points) - 1 else last_true(ok, points[k], points[k + 1], tol_km)
    return None


def first_true_scan(ok: Check, low: float, high: float, step: float, tol_km: float) -> float | None:
    """The lower edge of the first stretch of [``low``, ``high``] (km) where ``ok`` holds (as :func:`last_true_scan`
    the other way); None when no grid point holds."""
    points = _grid(low, high, step)
    for k, km in enumerate(points):
        if ok(km):
            return km if k == 0 else first_true(ok, points[k - 1], km, tol_km)
    return None


def criteria_margin(row: ReachRow, goal: float) -> float:
    """The worst of final deviation / its goal and sharing spread / its goal (< 1: met); inf when some event's
    deviation never came back into the band."""
    if any(r is None for r in row.restore_s):
        return math.inf
    return max(row.final_deviation / goal, row.sharing_spread / SHARING_SPREAD)


@dataclass(frozen=True)
class SecureReach:
    """The secure reach of one profile.

    Attributes
    ----------
    profile : str
    km : float or None
        The secure reach (km); None when no length meets the three constraints.
    evaluated_km : float
        The length the figures below are at: the reach, or without one the longest length that meets the other
        constraints.
    attempts : list of int
        The fewest and most auto attempts over the links there.
    eps_sec : float or None
        The ε_sec chosen there (None: none of the ladder meets the target; the figures are at the smallest).
    key_bps, spend_bps : float
        A link's net key rate and spending there (bit/s).
    eps_per_hour : float
        ε per hour over the links there; ``eps_terms`` by term.
    binding : str
        The constraint whose limit is the reach (or that leaves none).
    criteria_km, sustainable_km, epsilon_km, epsilon_from_km : float or None
        Each constraint's limit (km): the longest length that meets the criteria (searched up to
        ``searched_km``), the longest with a sustainable key, and the stretch of lengths where ε per hour meets
        the target (from ``epsilon_from_km`` to ``epsilon_km``: the stretch that holds the reach; only lengths
        where the links make key count).
    runs : list of ReachRow
        The runs of the criteria, by length.
    note : str
        The verdict in a sentence.
    """

    profile: str
    km: float | None
    evaluated_km: float
    attempts: list
    eps_sec: float | None
    key_bps: float
    spend_bps: float
    eps_per_hour: float
    eps_terms: dict
    binding: str
    criteria_km: float | None
    sustainable_km: float | None
    epsilon_km: float | None
    epsilon_from_km: float | None
    searched_km: float
    runs: list = field(default_factory=list)
    note: str = ""

    def as_dict(self) -> dict:
        """One entry of ``secure_reach[]``."""
        return {**asdict(self), "runs": [asdict(r) for r in self.runs]}


def _binding(reach: float, limits: dict[str, float | None]) -> str:
    """The constraint with the smallest limit at or above ``reach`` (None limits: not binding)."""
    known = {name: km for name, km in limits.items() if km is not None}
    return min(known, key=lambda name: (known[name], list(limits).index(name))) if known else CRITERIA


def _km(x: float | None) -> str:
    return "—" if x is None else f"{x:.1f}"


def _note(r: dict, target: float, max_km: float) -> str:
    if r["km"] is not None:
        return (f"secure up to {r['km']:.1f} km, bound by {r['binding']}" +
                (f" (ε per hour meets {target:g} only from {r['epsilon_from_km']:.1f} km: shorter links make more "
                 "blocks than they spend, and every block's message tags count)"
                 if (r["epsilon_from_km"] or 0.0) > 0.0 else ""))
    if r["binding"] == CRITERIA:
        return "the criteria fail already at 0 km"
    if r["binding"] == SUSTAINABLE:
        return "no length has a sustainable key"
    where = (f"meets {target:g} only from {r['epsilon_from_km']:.1f} km, beyond" if r["epsilon_from_km"] is not None
             else f"exceeds {target:g} at every length up to")
    return (f"no secure length: ε per hour {where} the sustainable key's {_km(r['sustainable_km'])} km; at "
            f"{r['evaluated_km']:.1f} km the BB84 message tags alone give {r['eps_terms']['message_tags']:.2g} "
            "per hour, which no eps_sec moves")


#: runs one length of one profile at the ε_sec given: (profile, km, eps_sec) -> ReachRow
Runner = Callable[[str, float, float], ReachRow]


class _Profile:
    """The constraints of one profile, each length evaluated once."""

    def __init__(self, name: str, use: LinkUse, target: float, run: Runner):
        self.name, self.use, self.target, self.run = name, use, target, run
        self.profile = load_profile(name)
        self.points: dict[float, SecurePoint] = {}
        self.rows: dict[float, ReachRow] = {}

    def point(self, km: float) -> SecurePoint:
        if km not in self.points:
            self.points[km] = choose_epsilon(self.profile, km, self.use, self.target)
        return self.points[km]

    def sustainable(self, km: float) -> bool:
        return self.point(km).sustainable

    def secure(self, km: float) -> bool:
        # where a link makes no key its run starves, and ε per hour (no packet sent) says nothing
        return self.point(km).secure and self.point(km).link.key_bps > 0.0

    def analytic(self, km: float) -> bool:
        return self.sustainable(km) and self.secure(km)

    def met(self, km: float) -> bool:
        if km not in self.rows:
            self.rows[km] = self.run(self.name, km, self.point(km).link.eps_sec)
        return self.rows[km].met


def profile_reach(name: str, use: LinkUse, run: Runner, target: float = EPSILON_PER_HOUR, max_km: float = MAX_KM,
                  step_km: float = STEP_KM) -> SecureReach:
    """The secure reach of profile ``name`` for links used as ``use`` (:mod:`.secure_reach`), ``run`` judging the
    criteria at a length; lengths from 0 to ``max_km`` km, the analytic constraints on a grid of ``step_km``."""
    c = _Profile(name, use, target, run)
    sustainable = last_true_scan(c.sustainable, 0.0, max_km, step_km, TOL_KM)
    analytic = last_true_scan(c.analytic, 0.0, max_km, step_km, TOL_KM)
    reach: float | None
    eps_high: float | None
    if analytic is not None and c.met(analytic):
        criteria, reach = last_true(c.met, analytic, max_km, RUN_TOL_KM, RUN_TOL_REL), analytic
    else:
        criteria = last_true(c.met, 0.0, max_km if analytic is None else analytic, RUN_TOL_KM, RUN_TOL_REL)
        reach = None if criteria is None or analytic is None else last_true_scan(c.analytic, 0.0, criteria,
                                                                                 step_km, TOL_KM)
    if reach is not None:  # the stretch of lengths where ε meets the target that holds the reach
        beyond = first_true_scan(lambda km: not c.secure(km), reach, max_km, step_km, TOL_KM)
        eps_low, eps_high = first_true_scan(c.secure, 0.0, reach, step_km, TOL_KM), beyond or max_km
        binding = _binding(reach, {CRITERIA: None if criteria == max_km else criteria, SUSTAINABLE: sustainable,
                                   EPSILON: beyond})
        at = reach
    else:
        eps_low = first_true_scan(c.secure, 0.0, max_km, step_km, TOL_KM)
        eps_high = last_true_scan(c.secure, 0.0, max_km, step_km, TOL_KM)
        binding = CRITERIA if criteria is None else SUSTAINABLE if sustainable is None else EPSILON
        at = min(x for x in (sustainable, criteria) if x is not None) if binding == EPSILON else 0.0
    p = c.point(at)
    row: dict[str, Any] = {
        "profile": name, "km": reach, "evaluated_km": at, "attempts": [p.link.attempts, p.link.attempts],
        "eps_sec": p.eps_sec, "key_bps": p.link.key_bps, "spend_bps": p.link.spend_bps,
        "eps_per_hour": p.eps_per_hour, "eps_terms": p.terms(), "binding": binding, "criteria_km": criteria,
        "sustainable_km": sustainable, "epsilon_km": eps_high, "epsilon_from_km": eps_low, "searched_km": max_km,
        "runs": [c.rows[k] for k in sorted(c.rows)]}
    return SecureReach(**row, note=_note(row, target, max_km))


def _clean(value):
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: _clean(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_clean(v) for v in value]
    return value


@dataclass(frozen=True)
class SecureReachStudy:
    """The secure reach of every profile of a study; prints as markdown, writes JSON, plots its constraints.

    Attributes
    ----------
    scenario, controller : str
    target : float
        ε per hour at most (dimensionless per hour).
    supply : str
        The steady state's supply (:class:`~.steady_state.LinkUse`).
    rows : list of SecureReach
    curves : dict of str to list of dict
        Per profile, the analytic constraints on the plot's grid: ``km``, ``load`` (spending / net key rate),
        ``eps_ratio`` (ε per hour / target; NaN where the links make no key), ``eps_sec``.
    goal : float
        The criteria's final-deviation goal (Hz or a fraction of the nominal voltage).
    """

    scenario: str
    controller: str
    target: float
    supply: str
    rows: list
    curves: dict
    goal: float

    def markdown(self) -> str:
        """The table, a note per profile, and the criteria's runs."""
        lines = [f"Secure reach of {self.scenario} ({self.controller}, key_mode=otp, copy_attempts=auto; "
                 f"ε per hour ≤ {self.target:g}, {self.supply} supply):", "",
                 "| profile | secure reach (km) | attempts | eps_sec | key (bit/s) | spending (bit/s) | ε per hour | "
                 "binding | criteria to (km) | sustainable to (km) | ε ≤ target (km) |",
                 "|---|---|---|---|---|---|---|---|---|---|---|"]
        for r in self.rows:
            low, high = r.attempts
            eps = "none meets" if r.eps_sec is None else f"{r.eps_sec:g}"
            crit = _km(r.criteria_km) + (" (searched to)" if r.criteria_km == r.searched_km else "")
            window = "never" if r.epsilon_km is None else f"{_km(r.epsilon_from_km)} to {_km(r.epsilon_km)}"
            lines.append(f"| {r.profile} | {_km(r.km)} | {low if low == high else f'{low}-{high}'} | {eps} | "
                         f"{r.key_bps:.4g} | {r.spend_bps:.4g} | {r.eps_per_hour:.2g} | {r.binding} | {crit} | "
                         f"{_km(r.sustainable_km)} | {window} |")
        lines.append("")
        lines += [f"- {r.profile}: {r.note}" for r in self.rows]
        lines += ["", "| profile | fiber (km) | attempts | final deviation | sharing spread | criteria |",
                  "|---|---|---|---|---|---|"]
        for r in self.rows:
            lines += [f"| {r.profile} | {x.fiber_km:.1f} | {x.attempts_shown} | {x.final_deviation:.2e} | "
                      f"{x.sharing_spread:.2e} | {'met' if x.met else 'not met'} |" for x in r.runs]
        return "\n".join(lines) + "\n"

    def as_dict(self) -> dict:
        """``{"scenario", "controller", "epsilon_per_hour_target", "supply", "secure_reach": [...], "curves"}``."""
        return _clean({"scenario": self.scenario, "controller": self.controller,
                       "epsilon_per_hour_target": self.target, "supply": self.supply,
                       "secure_reach": [r.as_dict() for r in self.rows], "curves": self.curves})

    def write(self, outdir: Path | str) -> list[Path]:
        """``secure_reach.json`` and ``secure_reach.md`` in ``outdir``."""
        outdir = Path(outdir)
        outdir.mkdir(parents=True, exist_ok=True)
        paths = [outdir / "secure_reach.json", outdir / "secure_reach.md"]
        paths[0].write_text(json.dumps(self.as_dict(), indent=2) + "\n")
        paths[1].write_text(self.markdown())
        return paths

    def plot(self, outdir: Path | str) -> Path:
        """Per profile, the three constraints' margins against fiber length (each <= 1 where it holds: criteria
        metric / goal of the runs, spending / net key rate, ε per hour / target; log scale), the reach marked;
        ``secure_reach.png``."""
        from ..plots.style import new_figure, save

        fig, axes = new_figure(1, len(self.rows), width=5.5 * len(self.rows), height=4.2)
        for ax, r in zip(axes[0], self.rows, strict=True):
            curve = self.curves[r.profile]
            km = [c["km"] for c in curve]
            ax.plot(km, [min(c["load"], 1e4) for c in curve], "-", color="C0", label="spending / net key rate")
            ax.plot(km, [c["eps_ratio"] for c in curve], "-", color="C1", label="ε per hour / target")
            runs = sorted(r.runs, key=lambda x: x.fiber_km)
            ax.plot([x.fiber_km for x in runs], [min(criteria_margin(x, self.goal), 1e4) for x in runs], "o",
                    color="C2", label="criteria: worst metric / goal (runs)")
            ax.axhline(1.0, color="k", ls=":")
            ax.set_xlim(0.0, km[-1])
            if r.km is not None:
                ax.axvline(r.km, color="C3", ls="--", label=f"secure reach {r.km:.1f} km")
            ax.set_yscale("log")
            ax.set_xlabel("fiber length per link (km)")
            ax.set_ylabel("margin (≤ 1: holds)")
            ax.set_title(f"{r.profile}: bound by {r.binding}" if r.km is not None else f"{r.profile}: no secure "
                         f"length ({r.binding})", fontsize=9)
            ax.grid(True, which="both", alpha=0.3)
            ax.legend(fontsize=7)
        fig.suptitle(f"secure reach of {self.scenario} ({self.controller}, otp, auto attempts)")
        outdir = Path(outdir)
        outdir.mkdir(parents=True, exist_ok=True)
        path = outdir / "secure_reach.png"
        save(fig, path)
        return path


def _curve(name: str, use: LinkUse, target: float, high_km: float, points: int = 121) -> list[dict]:
    profile = load_profile(name)
    out = []
    for k in range(points):
        p = choose_epsilon(profile, high_km * k / (points - 1), use, target)
        ratio = p.eps_per_hour / target if p.link.key_bps > 0 else math.nan  # no key: the run starves, no ε
        out.append({"km": p.km, "load": p.link.load, "eps_ratio": ratio, "eps_sec": p.eps_sec})
    return out


def run_settings(use: LinkUse, steps: int, eps_sec: float, eps_cor: float) -> dict[str, str]:
    """The settings of a criteria run at a length: otp, auto attempts, ``eps_sec``, and a pre-shared pool that
    covers the ``steps`` steps at the most bits a step takes (auto's cap of attempts), at least the default."""
    cap = RunSettings.setting("copy_attempts").whole_bounds[1] or 1
    most = OtpLayout(use.check_fraction, copies_per_step(use.shots, cap)).bits
    pool = max(int(RunSettings.default("key_pool_bits")), steps * most + KEY_BITS)
    return {"key_mode": "otp", "eps_sec": repr(eps_sec), "eps_cor": repr(eps_cor), "key_pool_bits": str(pool),
            "copy_miss_target": repr(use.miss_target)}


def secure_reach_study(scenario_name: str = "ac-step-load", controller: str = "qsdc-keyed",
                       profiles: Sequence[str] = ("ghz-ingaas", "snspd-ull"), target: float = EPSILON_PER_HOUR,
                       supply: str = "continuous", overrides: dict | None = None, max_km: float = MAX_KM,
                       run: Runner | None = None, progress: Callable[[str], None] | None = None) -> SecureReachStudy:
    """The secure reach of every profile for ``scenario_name`` run by ``controller`` (a keyed controller), with
    ``overrides`` (settings, text) on every run; ``run`` the criteria's runner (default: :func:`~.link_reach
    .reach_row` in process)."""
    scenario = load_scenario(scenario_name, {**(overrides or {}), "key_mode": "otp", "copy_attempts": AUTO})
    if scenario.model not in FINAL_DEVIATION:
        raise ValueError(f"{scenario_name} is not a microgrid scenario (kind {scenario.kind}): no grid criteria")
    use = LinkUse.of(scenario, supply)
    settings = scenario.run_settings
    steps, shots = round(settings.t_end / settings.dt) + 1, settings.shots

    def default_run(profile: str, km: float, eps_sec: float) -> ReachRow:
        if progress is not None:
            progress(f"{profile} at {km:.1f} km")
        chosen = {**(overrides or {}), **run_settings(use, steps, eps_sec, use.eps_cor)}
        with warnings.catch_warnings():  # auto's cap is reached far out, on every link: the rows show it
            warnings.simplefilter("ignore", AttemptsCapped)
            return reach_row(scenario_name, controller, profile, km, shots, AUTO, chosen)

    rows = [profile_reach(p, use, run or default_run, target, max_km) for p in profiles]
    shown = max([1.0] + [x for r in rows for x in (r.km, r.sustainable_km, r.epsilon_km, r.criteria_km)
                         if x is not None])
    curves = {p: _curve(p, use, target, min(max_km, 1.2 * shown)) for p in profiles}
    return SecureReachStudy(scenario_name, controller, target, supply, rows, curves,
                            FINAL_DEVIATION[scenario.model][1])
