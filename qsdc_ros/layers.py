"""The layers of qsdc_ros, bottom up, and the import rule; ``tests/test_layers.py`` checks the source against them.

The rule: a module imports only from its own layer or the layers below, at the top of the module, and no
imports go round in a circle. An import inside a function is only for an optional heavy dependency
(:data:`LAZY`), or for a module of ours that imports one at its top (a ``plots`` module: matplotlib; a ROS node:
rclpy), so that the core runs, and is tested, where ROS is missing, and a run that draws nothing never loads
matplotlib. ``docs/architecture.md`` shows the same table.
"""

from __future__ import annotations

from typing import NamedTuple


class Layer(NamedTuple):
    """One layer: its name, the modules in it (each a module or a package of qsdc_ros, with all its submodules;
    the package ``qsdc_ros`` itself is only its ``__init__``), and what it holds."""

    name: str
    modules: tuple[str, ...]
    holds: str


#: bottom up; a module may import from its own layer and every layer before it in this tuple
LAYERS: tuple[Layer, ...] = (
    Layer("base", ("qsdc_ros", "qsdc_ros.layers"), "the version; this table"),
    Layer("quantum", ("qsdc_ros.quantum",), "qubit states, validation, registers, measurement, channel noise"),
    Layer("schema", ("qsdc_ros.schema",),
          "what scenario and parameter files describe: typed YAML with units and ScenarioError, graphs, events, "
          "the run settings (RunSettings), the kinds' specs"),
    Layer("security", ("qsdc_ros.security",),
          "the links' defences: link keys and keystores, check pairs, CUSUM, the estimation bound, BB84"),
    Layer("link", ("qsdc_ros.link",), "physical quantum links and their key rates"),
    Layer("otp", ("qsdc_ros.otp",),
          "the one-time-pad mode: key pools and the BB84 blocks that refill them, what a step takes, "
          "Wegman-Carter tags, what a link spends"),
    Layer("control, grid", ("qsdc_ros.control", "qsdc_ros.grid"), "controllers and their registry; plants"),
    Layer("scenario", ("qsdc_ros.scenario",),
          "scenario files loaded into a Scenario: settings, overrides, the kinds, the ring families"),
    Layer("metrics, plots", ("qsdc_ros.metrics", "qsdc_ros.plots"), "metrics of a run; matplotlib plots"),
    Layer("engine", ("qsdc_ros.engine",), "the in-process engine, run results, comparisons, sweeps"),
    Layer("eve", ("qsdc_ros.eve",),
          "the eavesdropper: intercept-resend, attacks on captured traffic, detection, the single-qubit experiment"),
    Layer("kme", ("qsdc_ros.kme",),
          "the ETSI GS QKD 014 key manager: its key store, HTTPS server, SAE client, certificates"),
    Layer("plan", ("qsdc_ros.plan",), "run plans: nodes, processes, hosts, topics"),
    Layer("ros", ("qsdc_ros.ros",), "the ROS 2 shell: nodes, wire formats, recordings, launcher, tools"),
    Layer("front end", ("qsdc_ros.cli", "qsdc_ros.demo"),
          "the command line, the demo"),
)

#: what a function may import (a module named here, or a submodule of it), and why it waits until a call needs it
LAZY: dict[str, str] = {
    "rclpy": "ROS 2: only the ROS shell uses it, and the core runs without it",
    "qsdc_msgs": "the project's ROS interfaces, built into the venv with ROS",
    "diagnostic_msgs": "ROS interfaces",
    "rosgraph_msgs": "ROS interfaces",
    "domain_coordinator": "ROS's test helper for a free ROS domain",
    "foxglove": "the live view's WebSocket server, only with --foxglove",
    "matplotlib": "plots, only when a run draws them",
    "aiohttp": "about 0.3 s to import: the ETSI GS QKD 014 KME and its SAE client, only with key_source=etsi014",
    "qutip": "about 1.5 s to import: only the Bloch-sphere plot and the benchmark's mesolve comparison",
    "scipy.signal": "about 1 s to import: only BB84's Toeplitz hashing",
    "pandapower": "benchmark grids, only qsdc import (the written scenarios run without it)",
    "testbed": "the benchmarks and the chaos harness of the source tree, not installed: only qsdc bench and qsdc chaos",
}


def layer_of(module: str) -> int | None:
    """The index in :data:`LAYERS` of ``module`` (a dotted name), by its longest listed prefix; None if unlisted."""
    best, found = -1, None
    for index, layer in enumerate(LAYERS):
        for name in layer.modules:
            if (module == name or (name != "qsdc_ros" and module.startswith(name + "."))) and len(name) > best:
                best, found = len(name), index
    return found


def is_lazy(module: str) -> bool:
    """Whether ``module`` (a third-party dotted name) is, or lies inside, one of :data:`LAZY`."""
    return any(module == name or module.startswith(name + ".") for name in LAZY)
