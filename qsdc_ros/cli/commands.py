"""The commands of ``qsdc``: for each, the module of this package that holds it and what it does in one line.

The top-level parser lists them from here; a command's module (its arguments, its function and the library it
calls) is imported only when that command runs, or when the whole parser is built. Every process of a ROS run
is a ``qsdc`` command, so it imports only what its own command needs.
"""

from __future__ import annotations

from typing import NamedTuple


class Command(NamedTuple):
    """Where a command lives (a module of ``qsdc_ros.cli``) and its one-line help."""

    module: str
    summary: str


COMMANDS = {
    "scenarios": Command("runs", "list the built-in scenarios, one line each"),
    "run": Command("runs", "run a scenario and write summary.json, trajectories.csv and plots"),
    "compare": Command("runs", "run several controllers on one scenario, overlay plot and metrics table"),
    "sweep": Command("runs", "run a scenario family (phase-ring, ac-ring) over its sizes; table and plot"),
    "demo": Command("runs", "the main job: ac-step-load with QSDC as a multi-process ROS run"),
    "plan": Command("plans", "write the run plan of a ROS run: nodes, processes, hosts, topics"),
    "host": Command("plans", "start one host's share of a run plan; stop when the run is done"),
    "collect": Command("plans", "bring the output folders of a multi-host run together"),
    "process": Command("nodes", "(ROS) one process of a run plan: its nodes on one executor"),
    "der": Command("nodes", "(ROS) one DER node: its controller and quantum register"),
    "plant": Command("nodes", "(ROS) the plant node: model, events, lockstep, /clock; writes the run's outputs"),
    "eavesdropper": Command("nodes", "(ROS) taps the plan's channel links and records them to the bag DIR/eve"),
    "recorder": Command("nodes", "(ROS) records measurements, commands, plant state, /clock, /diagnostics to "
                                 "DIR/run"),
    "forger": Command("nodes", "(ROS) false data injection on the link the plan names: forged or replayed packets"),
    "lifecycle": Command("nodes", "a running node's lifecycle state, or a transition (deactivate a DER: it unplugs)"),
    "plot": Command("recordings", "redraw a run's plots (and CSV, metrics) from its recording"),
    "replay": Command("recordings", "republish a recording's messages on their topics"),
    "health": Command("recordings", "summarise what every node of a ROS run reported on /diagnostics"),
    "layout": Command("recordings", "write a Foxglove layout for a scenario's runs (recorded or live)"),
    "attack": Command("security", "run the eavesdropping attacks on recorded channel traffic"),
    "intercept": Command("security", "intercept-resend in process: what it does to control, and the alarms"),
    "keys": Command("security", "BB84 key exchange on every link, alone: QBER, key lengths, refusals"),
    "detect": Command("security", "check pairs: false alarms and detection delay against the check fraction"),
    "keystore": Command("security", "make a keystore of fresh per-link keys for packet authentication"),
    "kme": Command("kme", "the ETSI GS QKD 014 key manager: test certificates (certs DIR), or serve a scenario's "
                          "links (serve SCENARIO)"),
    "link": Command("links", "physical quantum links: key rates, reach and QSDC's photon budget per fiber length"),
    "import": Command("imports", "a pandapower network (cigre-mv, mv-oberrhein, a JSON file) as an islanded AC "
                                 "scenario"),
    "bench": Command("bench", "measure speed (not a test)"),
    "chaos": Command("chaos", "a plan across its hosts under seeded overlapping faults; the invariants checked"),
}
