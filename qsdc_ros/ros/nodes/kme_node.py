"""The run's own key manager (role ``kme``): an ETSI GS QKD 014 KME that serves the simulated links' keys.

A run with ``key_source = etsi014`` and no ``kme`` file has this node in its plan
(:mod:`qsdc_ros.kme`: the key store, the HTTPS server, the certificates). On
start it writes a test CA and the certificates of the KME and of every DER's SAE
(``der<i>``) into ``OUT/kme/``, starts the server on a free port of 127.0.0.1,
and writes the KME file the DERs read, ``OUT/kme/kme.yaml`` (``kme_url``,
``ca_cert``, ``sae_certs``). It serves every link's pool as the DERs would have
modelled it (pre-shared bits, then the link's BB84 blocks) at the simulated time
of ``/clock``. Its status counts the calls and the refusals.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

from ...kme.certs import write_certs
from ...kme.config import write_kme_file
from ...kme.server import KmeServer
from ...kme.store import KeyStore, scenario_sources
from ...plan.model import RunPlan
from .command import parse
from .diagnostics import OK, WARN, Status
from .hosting import host
from .plan_node import PlanNode

#: the run's own KME's folder in the run's output folder: its certificates and the KME file
KME_FOLDER = "kme"
#: the KME file the DERs read there
KME_FILE = "kme.yaml"


class KmeNode(PlanNode):
    """The KME of a run plan, serving the links of its scenario.

    Parameters
    ----------
    context : rclpy.context.Context
    plan : RunPlan
    name : str
    folder : Path
        Where its certificates and KME file go (``OUT/kme``).
    scenario : Scenario
    """

    def __init__(self, context, plan: RunPlan, name: str, folder: Path, scenario):
        super().__init__(context, plan, name)
        self.scenario = scenario
        self.folder = Path(folder)
        self.now = 0.0  # simulated time (s), from /clock
        self.store = KeyStore(scenario_sources(scenario), key_size=scenario.run_settings.kme_key_bits,
                              clock=lambda: self.now, seed=scenario.run_settings.seed)
        for topic in plan.reads(name):
            if topic.kind == "clock":
                self.subscription(topic, self.on_clock)
        write_certs(self.folder, [f"der{i}" for i in scenario.der_ids])
        self.server: Any = KmeServer(self.store, certs=self.folder)
        self.server.start()
        tmp = self.folder / f".{KME_FILE}.tmp"
        write_kme_file(tmp, self.server.url, self.folder / "ca.crt", self.folder)
        os.replace(tmp, self.folder / KME_FILE)  # the DERs never read half a file
        self.create_timer(0.05, self.check_ready)
        self.get_logger().info(f"KME of {scenario.name} serving {len(self.store.sources)} links at {self.server.url}")

    @classmethod
    def from_plan(cls, context, plan: RunPlan, name: str, out_dir, scenario, resume: bool = False) -> KmeNode:
        if out_dir is None:
            raise ValueError("the run's own KME needs an output folder (--out DIR) for its certificates")
        return cls(context, plan, name, Path(out_dir) / KME_FOLDER, scenario)

    def on_clock(self, msg) -> None:
        self.now = msg.clock.sec + 1e-9 * msg.clock.nanosec

    def status(self) -> Status:
        counts, refused = dict(self.store.counts), dict(self.store.refused)
        calls = {f"{kind}_calls": sum(n for (k, *_), n in counts.items() if k == kind)
                 for kind in ("status", "enc_keys", "dec_keys")}
        level = WARN if refused else OK
        text = f"{calls['enc_keys_calls']} enc_keys, {calls['dec_keys_calls']} dec_keys calls at t = {self.now:.2f} s"
        if refused:
            text += "; refused " + ", ".join(f"{n} with {code}" for code, n in sorted(refused.items()))
        return Status(level, text, {**calls, **{f"refused_{code}": n for code, n in refused.items()},
                                    "url": self.server.url})

    def report(self) -> None:
        """Log the calls per kind and link (``KME served: {"enc_keys der1>der2": n, ...}``) and the summary line."""
        calls = {f"{kind} {master}>{slave}": n for (kind, master, slave), n in sorted(self.store.counts.items())}
        self.get_logger().info(f"KME served: {json.dumps(calls)}")
        self.get_logger().info(f"KME: {self.store.summary()}")

    def close(self) -> None:
        self.server.stop()
        super().close()


def main(argv: list[str] | None = None) -> int:
    """``qsdc_kme --plan P --out DIR`` (``ros2 run qsdc_ros qsdc_kme ...``): the run's own KME of a run plan in
    this process, until the run is done or SIGINT/SIGTERM; the exit status."""
    return host(parse("kme", argv), {"kme": KmeNode})
