"""Topic names of a qsdc_ros network (documented in the README)."""

from __future__ import annotations


def channel_topic(source: int, destination: int) -> str:
    """The quantum-channel link from DER ``source`` to DER ``destination``."""
    return f"/qsdc/channel/der{source}_to_der{destination}"


def measurement_topic(der_id: int) -> str:
    return f"/qsdc/der{der_id}/measurement"


def command_topic(der_id: int) -> str:
    return f"/qsdc/der{der_id}/command"
