"""A Foxglove layout for a run: plots of f_i, n_iP_i, φ_i, one DER's Bloch vector, and the diagnostics panels.

The layout is written in the format the Foxglove app exports and imports
(*Layouts > Import from file*): ``configById`` (one config per panel id
``Type!id``) and ``layout``, a tree of splits. Every plotted path is a topic
the run recorder records and the live view serves, and a field of its message,
so the same layout shows a recording (``DIR/run``) and a live run
(``--foxglove``). No ROS here: topic names come from the plan's topic module.
"""

from __future__ import annotations

import json

from ...plan import topics as names

#: fields plotted per DER: (panel id, title, topic of DER i, field, series label)
PER_DER = (
    ("Plot!frequency", "Frequency f_i (Hz; DC: voltage V_i, V)", names.measurement_topic, "local_value", "f"),
    ("Plot!sharing", "Sharing n_i P_i (Hz; DC: m_i I_i, V)", names.measurement_topic, "sharing_signal", "nP"),
    ("Plot!phase", "Phase phi_i (rad)", names.command_topic, "phase", "phi"),
)
BLOCH = ("bloch_x", "bloch_y", "bloch_z")


def _plot(title: str, series: list[tuple[str, str]]) -> dict:
    """A Plot panel's config: one series per (message path, label), against the time messages were received."""
    return {"title": title, "paths": [{"value": path, "label": label, "enabled": True,
                                       "timestampMethod": "receiveTime"} for path, label in series],
            "showLegend": True, "legendDisplay": "floating", "showPlotValuesInLegend": True, "isSynced": True,
            "xAxisVal": "timestamp", "sidebarDimension": 240}


def _split(first, second, direction: str, percent: float = 50.0) -> dict:
    return {"first": first, "second": second, "direction": direction, "splitPercentage": percent}


def layout(der_ids: list[int], bloch_der: int | None = None) -> dict:
    """The layout of a run of DERs ``der_ids``, with the Bloch components of DER ``bloch_der`` (default the first).

    Returns
    -------
    dict
        ``configById``, ``globalVariables``, ``userNodes``, ``playbackConfig`` and ``layout``, as Foxglove
        exports a layout.
    """
    bloch_der = der_ids[0] if bloch_der is None else bloch_der
    if bloch_der not in der_ids:
        raise ValueError(f"no DER {bloch_der}; the DERs are {der_ids[0]}-{der_ids[-1]}")
    config = {pid: _plot(title, [(f"{topic(i)}.{field}", f"{label}_{i}") for i in der_ids])
              for pid, title, topic, field, label in PER_DER}
    config["Plot!bloch"] = _plot(f"Bloch vector of DER {bloch_der}'s own qubit (after each step)",
                                 [(f"{names.command_topic(bloch_der)}.{c}", f"<sigma_{c[-1]}>") for c in BLOCH])
    config["DiagnosticSummary!nodes"] = {"topicToRender": names.DIAGNOSTICS, "minLevel": 0, "pinnedIds": [],
                                         "hardwareIdFilter": "", "sortByLevel": True}
    config["DiagnosticStatusPanel!detail"] = {"topicToRender": names.DIAGNOSTICS, "selectedName": "plant",
                                              "numericPrecision": 3}
    plots = _split(_split("Plot!frequency", "Plot!sharing", "column"), "Plot!phase", "column", 66.7)
    side = _split("Plot!bloch", _split("DiagnosticSummary!nodes", "DiagnosticStatusPanel!detail", "column"),
                  "column", 40.0)
    return {"configById": config, "globalVariables": {}, "userNodes": {},
            "playbackConfig": {"speed": 1.0}, "layout": _split(plots, side, "row", 62.0)}


def layout_text(der_ids: list[int], bloch_der: int | None = None) -> str:
    """:func:`layout` as the JSON text of a layout file."""
    return json.dumps(layout(der_ids, bloch_der), indent=2) + "\n"


def message_paths(data: dict) -> list[str]:
    """Every message path (``/topic.field``) the panels of layout ``data`` read."""
    return [p["value"] for config in data["configById"].values() for p in config.get("paths", [])]
