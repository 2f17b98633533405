"""Registration of the built-in scenario kinds (:mod:`qsdc_ros.scenario` imports this module, so every
scenario file of a built-in kind loads)."""

from __future__ import annotations

from ..schema.ac import parse_ac_spec
from ..schema.dc import parse_dc_spec
from ..schema.eve import EveSettings, parse_eve_spec
from ..schema.phase import parse_phase_spec
from ..schema.settings import RunSettings
from .ac_ring import AcRingSettings, parse_ac_ring_spec
from .loader import register_kind
from .phase_ring import PhaseRingSettings, parse_phase_ring_spec

register_kind("phase", RunSettings, parse_phase_spec)
register_kind("eve", EveSettings, parse_eve_spec)
register_kind("ac", RunSettings, parse_ac_spec)
register_kind("dc", RunSettings, parse_dc_spec)
register_kind("ac-ring", AcRingSettings, parse_ac_ring_spec, model="ac")
register_kind("phase-ring", PhaseRingSettings, parse_phase_ring_spec, model="phase")
