"""How well check pairs catch an eavesdropper: failure rates, false alarms and detection delays, measured.

Everything runs one directed link through the code the DERs run -- the
sender's :func:`~qsdc_ros.control.links.link_pair`, the attacker of
:mod:`qsdc_ros.eve.intercept_resend`, the receiver's
:class:`~qsdc_ros.control.links.IncomingLink` with its CUSUM -- without a
plant. Only check steps can move the test, and the attacker decides packet by
packet from a hash, so the simulation skips the data steps: it asks the key
stream which steps are checks and sends only those.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..control.links import IncomingLink, link_pair
from ..security.estimation import CHECK_FAILURE_BOUND
from ..security.link_keys import LinkKeys
from ..security.sequential_test import FALSE_ALARMS_PER_LINK_HOUR, design_cusum
from .intercept_resend import ATTACKERS

#: per-copy check failure of each attacker over the data distribution, noiseless: measure (1 - E[x^2])/2, estimate 7/32
ATTACK_FAILURE = {"measure": 3.0 / 8.0, "estimate": CHECK_FAILURE_BOUND}
LINK = (1, 2)


def attack_failure(attacker: str, channel_noise: float) -> float:
    """Per-copy failure probability of ``attacker``'s forwarded copies after the channel noise (dimensionless)."""
    return (1.0 - channel_noise) * ATTACK_FAILURE[attacker] + channel_noise / 2.0


def _link(seed: int, check_fraction: float, channel_noise: float, design, attacker: str | None,
          attack_fraction: float):
    """Sender's key stream, receiver's end (with ``design``'s test, if any) and the attacker of one link."""
    keys = LinkKeys.pre_shared(seed, [LINK])
    receiver = IncomingLink(*LINK, seed, keys.stream(*LINK, check_fraction), channel_noise, design)
    eve = ATTACKERS[attacker]({LINK}, seed, attack_fraction) if attacker else None
    return keys.stream(*LINK, check_fraction), receiver, eve


def _check_pairs(sender, eve, seed: int):
    """(step, pair as it reaches the receiver) of each check step of the link, in order, without end."""
    rng = np.random.default_rng([seed, 0xD37])
    step = 0
    while True:
        if sender.draw(step).check:
            pair = link_pair(sender, step, rng.uniform(0.0, math.pi), rng.uniform(-math.pi, math.pi))
            yield step, pair if eve is None else eve(step, *LINK, pair)
        step += 1


def failure_rates(attacker: str | None, pairs: int = 20000, seed: int = 0, channel_noise: float = 0.0) -> dict:
    """Measured check failures of ``attacker`` (None: an honest link) on ``pairs`` check pairs.

    Returns
    -------
    dict
        ``copy`` (failed copies / copies) and ``pair`` (pairs with a failed copy / pairs),
        with their standard errors ``copy_se``, ``pair_se``.
    """
    sender, receiver, eve = _link(seed, 0.5, channel_noise, None, attacker, 1.0)
    failed_copies = failed_pairs = 0
    for n, (step, pair) in enumerate(_check_pairs(sender, eve, seed), start=1):
        failed = sum(receiver.check(step, receiver.through_channel(pair)))
        failed_copies += failed
        failed_pairs += failed > 0
        if n == pairs:
            break
    p_copy, p_pair = failed_copies / (2 * pairs), failed_pairs / pairs
    return {"copy": p_copy, "copy_se": math.sqrt(p_copy * (1 - p_copy) / (2 * pairs)),
            "pair": p_pair, "pair_se": math.sqrt(p_pair * (1 - p_pair) / pairs), "pairs": pairs}


def alarm_step(seed: int, check_fraction: float, channel_noise: float, dt: float, attacker: str | None,
               attack_fraction: float = 1.0, max_steps: int = 10 ** 6) -> int | None:
    """The step at which the receiver's test alarms on one link (None if not within ``max_steps``)."""
    design = design_cusum(channel_noise, check_fraction, dt)
    sender, receiver, eve = _link(seed, check_fraction, channel_noise, design, attacker, attack_fraction)
    for step, pair in _check_pairs(sender, eve, seed):
        if step >= max_steps:
            return None
        receiver.accept(step, pair)
        if receiver.raised:
            return step
    return None


@dataclass
class DetectionReport:
    """Per check fraction f: the test, its false alarms and the attackers' detection delays."""

    channel_noise: float
    dt: float
    rows: list[dict] = field(default_factory=list)
    failures: dict = field(default_factory=dict)

    def markdown(self) -> str:
        """The table of ``qsdc detect``: one row per f."""
        lines = [f"channel noise p = {self.channel_noise:g}, dt = {self.dt * 1e3:g} ms, target "
                 f"{FALSE_ALARMS_PER_LINK_HOUR:g} false alarms per link-hour", "",
                 "| f | CUSUM w, H | false alarms per link-hour (exact) | measured (alarms / link-hours) | "
                 "delay, measure: expected / median / 95 % (s) | delay, estimate: expected / median / 95 % (s) |",
                 "|---|---|---|---|---|---|"]
        for r in self.rows:
            cells = []
            for a in ATTACK_FAILURE:
                d = r["delay_s"][a]
                cells.append(f"{d['expected']:.3g} / {d['median']:.3g} / {d['p95']:.3g}")
            lines.append(f"| {r['check_fraction']:g} | {r['weight']}, {r['threshold']} | "
                         f"{r['false_alarms_per_hour']:.2g} | {r['measured_alarms']} / {r['link_hours']:g} | "
                         f"{cells[0]} | {cells[1]} |")
        if self.failures:
            lines += ["", "| attacker | failed copies (measured) | bound / analytic | failed pairs (measured) |",
                      "|---|---|---|---|"]
            for a, r in self.failures.items():
                expected = self.channel_noise / 2 if a == "honest" else attack_failure(a, self.channel_noise)
                lines.append(f"| {a} | {r['copy']:.4f} +- {r['copy_se']:.4f} | {expected:.4f} | "
                             f"{r['pair']:.4f} +- {r['pair_se']:.4f} |")
        return "\n".join(lines) + "\n"

    def as_json(self) -> dict:
        """``detect.json``: the noise, the step, the rows (without the attacked runs' alarm times) and the
        measured failure rates."""
        rows = [{**r, "delay_s": {a: {k: v for k, v in d.items() if k != "times"} for a, d in r["delay_s"].items()}}
                for r in self.rows]
        return {"channel_noise": self.channel_noise, "dt": self.dt, "rows": rows, "failure_rates": self.failures}

    def write(self, outdir) -> list[Path]:
        """``detect.md`` and ``detect.json`` in ``outdir``; the paths."""
        outdir = Path(outdir)
        outdir.mkdir(parents=True, exist_ok=True)
        md, js = outdir / "detect.md", outdir / "detect.json"
        md.write_text(self.markdown())
        js.write_text(json.dumps(self.as_json(), indent=2) + "\n")
        return [md, js]

    def plot(self, outdir) -> list[Path]:
        """``detect.png`` in ``outdir``; the paths."""
        from ..plots.detection import plot_detection

        return plot_detection(self, Path(outdir))


def detection_report(fractions, channel_noise: float = 0.01, dt: float = 0.01, trials: int = 200,
                     link_hours: float = 10.0, failure_pairs: int = 20000, seed: int = 0,
                     progress=None) -> DetectionReport:
    """Measure, for each check fraction, false alarms over ``link_hours`` honest link-hours and the detection
    delay of both attackers (on every packet of the link) over ``trials`` runs.

    Parameters
    ----------
    fractions : sequence of float
        Check fractions f in (0, 1).
    channel_noise : float
        Depolarizing probability p per qubit.
    dt : float
        Control step (s).
    trials : int
        Attacked runs per f and attacker.
    link_hours : float
        Honest link-hours simulated per f (as one-hour links with different keys).
    failure_pairs : int
        Check pairs for the measured failure rates of an honest link and of each attacker.
    """
    report = DetectionReport(channel_noise, dt)
    report.failures = {a or "honest": failure_rates(a, failure_pairs, seed, channel_noise)
                       for a in (None, *ATTACK_FAILURE)}
    hour_steps = round(3600.0 / dt)
    total = len(fractions) * (math.ceil(link_hours) + 2 * trials)
    done = 0
    for f in fractions:
        design = design_cusum(channel_noise, f, dt)
        alarms = 0
        for k in range(math.ceil(link_hours)):
            steps = hour_steps if k + 1 <= link_hours else int(hour_steps * (link_hours - k))
            alarms += alarm_step(seed + 1000 + k, f, channel_noise, dt, None, max_steps=steps) is not None
            done += 1
            if progress:
                progress(done, total)
        delays = {}
        for a in ATTACK_FAILURE:
            times = []
            for trial in range(trials):
                step = alarm_step(seed + 10 ** 6 + trial, f, channel_noise, dt, a)
                times.append(math.inf if step is None else (step + 1) * dt)
                done += 1
                if progress:
                    progress(done, total)
            expected = design.delay_copies(attack_failure(a, channel_noise)) / (2.0 * f / dt)
            delays[a] = {"expected": expected, "median": float(np.median(times)),
                         "p95": float(np.percentile(times, 95)), "max": float(np.max(times)), "times": times}
        report.rows.append({"check_fraction": f, "weight": design.weight, "threshold": design.threshold,
                            "false_alarms_per_hour": design.false_alarms_per_hour, "measured_alarms": alarms,
                            "link_hours": link_hours, "delay_s": delays})
    return report
