"""Scalar metrics of a run, by scenario kind. All angles in rad."""

from __future__ import annotations

import numpy as np


def wrap_angle(angle):
    """Map an angle (rad) or array of angles to (-pi, pi]."""
    return np.pi - np.mod(np.pi - np.asarray(angle), 2 * np.pi)


def phase_metrics(ids, columns: dict, target: float) -> dict:
    """Final error and spread of the phases phi_i(t_end) (rad) against ``target`` (rad)."""
    final = np.array([columns[f"phi_{i}"][-1] for i in ids])
    return {
        "final_phase_error": float(np.max(np.abs(wrap_angle(final - target)))),
        "final_phase_spread": float(np.max(final) - np.min(final)),
        "target_phase": float(target),
        "final_phases": {str(i): float(v) for i, v in zip(ids, final)},
    }


def compute(scenario, columns: dict) -> dict:
    if scenario.kind == "phase":
        return phase_metrics(scenario.spec.ids, columns, scenario.spec.target_phase)
    return {}
