"""Registration of the built-in scenario kinds (:mod:`qsdc_ros.scenario` imports this module, so every
scenario file of a built-in kind loads)."""

from __future__ import annotations

from ..spec.ac import parse_ac_spec
from ..spec.dc import parse_dc_spec
from ..spec.eve import EVE_SETTINGS, parse_eve_spec
from ..spec.phase import parse_phase_spec
from .ac_ring import RING_SETTINGS as AC_RING_SETTINGS, parse_ac_ring_spec
from .loader import register_kind
from .phase_ring import RING_SETTINGS as PHASE_RING_SETTINGS, parse_phase_ring_spec

register_kind("phase", {}, parse_phase_spec)
register_kind("eve", EVE_SETTINGS, parse_eve_spec)
register_kind("ac", {}, parse_ac_spec)
register_kind("dc", {}, parse_dc_spec)
register_kind("ac-ring", AC_RING_SETTINGS, parse_ac_ring_spec, model="ac")
register_kind("phase-ring", PHASE_RING_SETTINGS, parse_phase_ring_spec, model="phase")
