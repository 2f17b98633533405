"""The single-qubit eavesdropping experiment (paper Figs. M1 and M222)."""

from __future__ import annotations

from dataclasses import dataclass

from .reader import Section

EVE_SETTINGS = {
    "phase": ("angle", "phase phi encoded in the qubit (rad)"),
    "shots": ("count", "shots per measurement circuit (X, Y and Z each)"),
    "trials": ("count", "independent repetitions for the error statistics"),
    "seed": ("integer", "seed of the sampled outcomes"),
}


@dataclass(frozen=True)
class EveSpec:
    """Nothing beyond the settings: the experiment is fixed by the paper."""


def parse_eve_spec(top: Section, settings: dict | None = None) -> EveSpec:
    """The eve-single-qubit scenario has no section of its own; its settings say everything."""
    return EveSpec()
