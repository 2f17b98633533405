"""Intercept-resend in process: one scenario run clean and with Eve on chosen links, what she does to control and
the alarms the receivers' check pairs raise (``qsdc intercept``)."""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

from ..control.registry import controller_kind, quantum_names
from ..engine import RunResult, run_inproc
from ..engine.factory import UnsupportedController, check_controller
from ..scenario.loader import Scenario
from .intercept_resend import ATTACKERS, Bb84InterceptResend

#: the metrics compared, clean against attacked (each scenario model has some of them)
METRICS = ("final_freq_dev_hz", "final_sharing_spread", "final_voltage_dev", "final_phase_error")


def check_intercept(scenario: Scenario, controller: str) -> None:
    """UnsupportedController, saying why, unless Eve can intercept-resend on ``scenario``'s links under
    ``controller`` (a scenario of DERs on a graph and a controller with quantum links)."""
    if scenario.model not in ("phase", "ac", "dc"):
        raise UnsupportedController(f"{scenario.name} has no links to intercept")
    check_controller(scenario, controller)
    if controller not in quantum_names():
        raise UnsupportedController(f"intercept-resend needs a quantum controller, not {controller}")


@dataclass
class InterceptComparison:
    """The two runs of :func:`intercept`.

    Attributes
    ----------
    scenario : Scenario
    controller, attacker : str
        The controller, and Eve's attacker (``measure`` or ``estimate``).
    links : list of (int, int), optional
        The directed links she sat on; None for all.
    clean, attacked : RunResult
        The run without her and the run with her (its ``alarms`` are what the check pairs caught).
    attack : dict
        What she did: pairs intercepted, the share of packets taken, the swap-test failure per pair, ...
    """

    scenario: Scenario
    controller: str
    attacker: str
    links: list | None
    clean: RunResult
    attacked: RunResult
    attack: dict

    def metrics(self) -> dict:
        """``{metric: {"clean": value, "intercept-resend": value}}`` for the :data:`METRICS` the runs have."""
        return {k: {"clean": self.clean.metrics[k], "intercept-resend": self.attacked.metrics[k]}
                for k in METRICS if k in self.clean.metrics}

    def as_json(self) -> dict:
        """``intercept.json``: the metrics side by side, what she did, the alarms, the links."""
        return {"metrics": self.metrics(), "attack": self.attack, "alarms": self.attacked.alarms,
                "links": "all" if self.links is None else [f"{i}>{j}" for i, j in self.links]}

    def markdown(self) -> str:
        """The metrics as a markdown table, clean against attacked."""
        lines = [f"| metric | clean | intercept-resend ({self.attacker}) |", "|---|---|---|"]
        lines += [f"| {k} | {v['clean']:.4g} | {v['intercept-resend']:.4g} |" for k, v in self.metrics().items()]
        return "\n".join(lines) + "\n"

    def write(self, outdir) -> list[Path]:
        """The attacked run into ``outdir`` (its ``summary.json`` lists the alarms), the clean one into
        ``outdir/clean``, and ``outdir/intercept.json``; the paths."""
        outdir = Path(outdir)
        paths = self.attacked.write(outdir) + self.clean.write(outdir / "clean")
        report = outdir / "intercept.json"
        report.write_text(json.dumps(self.as_json(), indent=2) + "\n")
        return [*paths, report]

    def plot(self, outdir) -> list[Path]:
        """The attacked run's plots (alarms as red dashed lines); the paths."""
        return self.attacked.plot(Path(outdir))


def intercept(scenario: Scenario, controller: str, links=None, attacker: str = "measure", fraction: float = 1.0,
              progress_factory=None) -> InterceptComparison:
    """Run ``scenario`` in process twice, clean and with Eve intercept-resending on ``links``.

    Parameters
    ----------
    scenario : Scenario
        Its seed seeds her too; with ``link_keys = bb84`` and a keyed controller she also intercept-resends the
        BB84 exchange of her links before the run (those links are then refused).
    controller : str
        A controller with quantum links.
    links : iterable of (int, int), optional
        The directed links she sits on (default all).
    attacker : {"measure", "estimate"}
        One measurement per copy, or the optimal two-copy estimate resent as identical twins.
    fraction : float
        The share of those links' packets she takes, in (0, 1].
    progress_factory : callable, optional
        ``progress_factory(label)`` -> a ``progress(done, total)`` callback (or None) per run, labelled
        ``clean`` and ``with Eve (ATTACKER)``.

    Raises
    ------
    UnsupportedController
        See :func:`check_intercept`.
    ValueError
        For a ``fraction`` outside (0, 1].
    """
    check_intercept(scenario, controller)
    seed = scenario.settings.seed
    eve = ATTACKERS[attacker](links, seed=seed, fraction=fraction)
    exchange_eve = None
    if controller_kind(controller).keyed and scenario.run_settings.link_keys == "bb84":
        exchange_eve = Bb84InterceptResend(links, seed=seed)

    def progress(label):
        return progress_factory(label) if progress_factory else None

    clean = run_inproc(scenario, controller, progress("clean"))
    attacked = run_inproc(scenario, controller, progress(f"with Eve ({attacker})"), channel=eve,
                          key_exchange_eve=exchange_eve)
    return InterceptComparison(scenario, controller, attacker, None if links is None else list(links), clean,
                               attacked, eve.summary(scenario.n_steps))
