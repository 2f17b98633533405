"""The run plan: one object that describes a ROS run completely, and its YAML form. No ROS here.

A plan names the scenario and its settings, the run id, the ROS domain and
discovery, every node (DER i, plant, eavesdropper, recorder, forger) with the
process it lives in and the host that process runs on, and every topic with
its writer nodes, reader nodes and QoS. The launcher, each node's readiness
wait, the plant's expectations and the benchmarks are all derived from it:
one process per DER, several DERs per process and a run spread over several
hosts are the same code with a different plan.
"""

from __future__ import annotations

import math
import os
import re
from collections.abc import Collection
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import yaml

from ..scenario.loader import Scenario, load_scenario
from ..schema.errors import ScenarioError
from ..schema.reader import MISSING, Section, load_yaml
from .options import DEFAULTS
from .topics import QOS_NAMES, TOPIC_KINDS

VERSION = 1
ROLES = ("der", "plant", "eavesdropper", "recorder", "forger", "kme")
#: the order a run stops in: attackers first, then the lockstep, the recorders last
STOP_STAGE = {"forger": 0, "der": 1, "plant": 1, "eavesdropper": 2, "recorder": 2, "kme": 2}
#: topics no node's readiness waits for: a late reader still gets what matters, the latched announcements or
#: the next periodic status
UNGATED_KINDS = ("ready", "diagnostics")
DISCOVERY = ("localhost", "subnet", "peers")
EXECUTORS = ("events", "single")
ATTACKS = ("forge", "replay")
INTERCEPT_ATTACKERS = ("measure", "estimate")


class PlanError(ScenarioError):
    """A plan file (or a request for a plan) is broken; the message names the file (or option) and the key."""

    def __init__(self, source: str, key: str, problem: str):
        super().__init__(source, key, problem)
        if not key:  # an option of qsdc plan, say: "--links: no link 1>9 in the communication graph"
            self.args = (f"{self.source}: {self.problem}",)


@dataclass(frozen=True)
class Link:
    """A directed link: DER ``source`` sends to DER ``destination``; written ``source>destination``."""

    source: int
    destination: int

    def __str__(self) -> str:
        return f"{self.source}>{self.destination}"

    @classmethod
    def parse(cls, text: str) -> Link:
        """``"1>2"`` -> Link(1, 2); ValueError otherwise."""
        try:
            i, j = (int(x) for x in str(text).split(">"))
        except ValueError:
            raise ValueError(f"a link is written I>J, got {text!r}") from None
        return cls(i, j)


@dataclass(frozen=True)
class NodeSpec:
    """One ROS node of the run.

    Attributes
    ----------
    name : str
        Unique in the plan: ``der<i>``, ``plant``, ``eavesdropper``, ``recorder``, ``forger``.
    role : str
        One of :data:`ROLES`.
    process : str
        The process that hosts it.
    der_id : int, optional
        The DER (role ``der``).
    file : str, optional
        The recording a recorder writes (a rosbag2 bag directory), relative to the run's output folder.
    intercept_resend : bool
        Eavesdropper: forward every tapped packet on the topic its receiver reads, measured and resent on the
        attacked links (``links``, default all) for a ``fraction`` of the packets, by ``attacker``. With BB84
        link keys she also measures every qubit of the attacked links' exchanges in a random basis and resends
        it as found (``fraction`` and ``attacker`` apply to the control packets only).
    attacker : {"measure", "estimate"}, optional
        Eavesdropper with intercept-resend: one-copy measurements per twin, or the optimal two-copy estimate
        resent as identical twins.
    links : tuple of Link
        Eavesdropper with intercept-resend: the links she attacks (empty: all she taps).
    fraction : float
        Eavesdropper with intercept-resend: the share of packets she takes on those links (0, 1].
    attack : str, optional
        Forger: ``forge`` or ``replay``.
    link : Link, optional
        Forger: the attacked link.
    value : float, optional
        Forger: the forged phase (rad) or the replay lag (steps).
    foxglove : str, optional
        Recorder: ``HOST:PORT`` where it also serves what it records to Foxglove, live.
    """

    name: str
    role: str
    process: str
    der_id: int | None = None
    file: str | None = None
    intercept_resend: bool = False
    attacker: str | None = None
    links: tuple = ()
    fraction: float = 1.0
    attack: str | None = None
    link: Link | None = None
    value: float | None = None
    foxglove: str | None = None


#: where ``--foxglove`` serves when given no address
FOXGLOVE_DEFAULT = "127.0.0.1:8765"


def parse_foxglove(text: str | int) -> str:
    """``8765``, ``0.0.0.0:8765`` or ``localhost:8765`` -> ``HOST:PORT`` (host 127.0.0.1 by default);
    ValueError naming the form otherwise."""
    text = str(text).strip()
    host, _, port = text.rpartition(":")
    host = host or FOXGLOVE_DEFAULT.split(":")[0]
    if not port.isdigit() or not 0 <= int(port) <= 65535 or not re.fullmatch(r"[A-Za-z0-9.\-]+", host):
        raise ValueError(f"the live view address is [HOST:]PORT with a port 0-65535, e.g. 8765 or 0.0.0.0:8765; "
                         f"got {text!r}")
    return f"{host}:{int(port)}"


@dataclass(frozen=True)
class ProcessSpec:
    """One OS process: the host it runs on and the nodes it hosts (one executor for all of them)."""

    name: str
    host: str
    nodes: tuple[str, ...]


@dataclass(frozen=True)
class TopicSpec:
    """One topic: its type, the QoS its writers offer, what it carries, its writer and reader nodes."""

    name: str
    type: str
    qos: str
    kind: str
    writers: tuple[str, ...]
    readers: tuple[str, ...]
    der: int | None = None
    link: Link | None = None


@dataclass(frozen=True)
class HostSpec:
    """A machine (or network namespace) of the run; ``address`` is what its peers reach it at, if set."""

    name: str
    address: str | None = None


@dataclass(frozen=True)
class RosSettings:
    """ROS settings every process of the run applies.

    Attributes
    ----------
    domain_id : int, optional
        ROS_DOMAIN_ID (0-101); None: ``qsdc run`` picks a free one on this host.
    discovery : {"localhost", "subnet", "peers"}
        ROS_AUTOMATIC_DISCOVERY_RANGE, or static peers (``peers``) for networks without multicast.
    peers : tuple of str
        Addresses of the hosts (discovery ``peers``).
    executor : {"events", "single"}
        The rclpy executor of every process.
    lifecycle : bool
        The nodes offer the lifecycle_msgs services, and the DERs write the plug topic
        (:attr:`~qsdc_ros.plan.options.PlanOptions.lifecycle`).
    """

    domain_id: int | None = None
    discovery: str = "localhost"
    peers: tuple[str, ...] = ()
    executor: str = DEFAULTS.executor
    lifecycle: bool = DEFAULTS.lifecycle


@dataclass(frozen=True)
class LockstepSettings:
    """Timing of the lockstep (s): a DER's answer timeout at the plant, a neighbour's at a DER, start-up
    (the fields of :class:`~qsdc_ros.plan.options.PlanOptions` of the same names, and their defaults)."""

    timeout: float = DEFAULTS.timeout
    neighbour_timeout: float = DEFAULTS.neighbour_timeout
    startup_timeout: float = DEFAULTS.startup_timeout
    realtime: bool = DEFAULTS.realtime


@dataclass(frozen=True)
class RunPlan:
    """A ROS run, completely: scenario, settings, ROS, lockstep, hosts, processes, nodes, topics.

    Build one with :func:`qsdc_ros.plan.build_plan`, save it with :meth:`save`, read one with
    :func:`load_plan`. Derived views (who writes and reads what, which nodes announce ready, the
    processes of a host) are methods, so no fact is held twice.
    """

    run_id: str
    scenario: str
    controller: str
    settings: dict[str, str]
    ros: RosSettings
    lockstep: LockstepSettings
    hosts: dict[str, HostSpec]
    processes: dict[str, ProcessSpec]
    nodes: dict[str, NodeSpec]
    topics: dict[str, TopicSpec]
    keystore: str | None = None
    output: str | None = None
    source: str = field(default="<plan>", compare=False)
    #: node -> the topics it writes, and reads (made by __post_init__)
    _writes: dict[str, list[TopicSpec]] = field(default_factory=dict, repr=False, compare=False)
    _reads: dict[str, list[TopicSpec]] = field(default_factory=dict, repr=False, compare=False)

    def __post_init__(self) -> None:
        writes: dict[str, list[TopicSpec]] = {n: [] for n in self.nodes}
        reads: dict[str, list[TopicSpec]] = {n: [] for n in self.nodes}
        for topic in self.topics.values():
            for n in topic.writers:
                writes[n].append(topic)
            for n in topic.readers:
                reads[n].append(topic)
        object.__setattr__(self, "_writes", writes)
        object.__setattr__(self, "_reads", reads)

    # --- derived views --------------------------------------------------------------
    def writes(self, node: str) -> list[TopicSpec]:
        """The topics ``node`` publishes."""
        return self._writes[node]

    def reads(self, node: str) -> list[TopicSpec]:
        """The topics ``node`` subscribes to."""
        return self._reads[node]

    def records(self, node: str) -> list[TopicSpec]:
        """The topics recorder ``node`` writes into its bag: what it reads but the run's end (for its process)
        and, for the eavesdropper, /diagnostics (read only to check her bag against the writers' counts)."""
        skipped = ("run_end", "diagnostics") if self.node(node).role == "eavesdropper" else ("run_end",)
        return [t for t in self.reads(node) if t.kind not in skipped]

    def node(self, name: str) -> NodeSpec:
        """The node ``name``; PlanError naming the known ones otherwise."""
        if name not in self.nodes:
            raise PlanError(self.source, "nodes", f"no node {name!r}; the plan has: {', '.join(self.nodes)}")
        return self.nodes[name]

    def process(self, name: str) -> ProcessSpec:
        """The process ``name``; PlanError naming the known ones otherwise."""
        if name not in self.processes:
            raise PlanError(self.source, "processes",
                            f"no process {name!r}; the plan has: {', '.join(self.processes)}")
        return self.processes[name]

    def host(self, name: str) -> HostSpec:
        """The host ``name``; PlanError naming the known ones otherwise."""
        if name not in self.hosts:
            raise PlanError(self.source, "hosts", f"no host {name!r}; the plan has: {', '.join(self.hosts)}")
        return self.hosts[name]

    def processes_on(self, host: str) -> list[ProcessSpec]:
        """The processes of ``host``, in plan order."""
        self.host(host)
        return [p for p in self.processes.values() if p.host == host]

    def nodes_of(self, process: str) -> list[NodeSpec]:
        """The nodes hosted by ``process``."""
        return [self.nodes[n] for n in self.process(process).nodes]

    def host_of(self, node: str) -> str:
        """The host the node ``node`` runs on."""
        return self.processes[self.node(node).process].host

    def ders(self) -> dict[int, str]:
        """DER id -> node name."""
        return {n.der_id: n.name for n in self.nodes.values() if n.role == "der" and n.der_id is not None}

    def by_role(self, role: str) -> list[NodeSpec]:
        """The nodes of ``role``, in plan order."""
        return [n for n in self.nodes.values() if n.role == role]

    @property
    def plant(self) -> NodeSpec:
        """The plant node (every plan has exactly one)."""
        return self.by_role("plant")[0]

    def announcers(self) -> list[str]:
        """Nodes that announce readiness on /qsdc/ready (all but the plant, which waits for them)."""
        return [n for n, spec in self.nodes.items() if spec.role != "plant"]

    def stop_stage(self, process: str) -> int:
        """When the process is stopped: 0 attackers, 1 DERs and plant, 2 recorders (its latest node's stage)."""
        return max(STOP_STAGE[n.role] for n in self.nodes_of(process))

    def ready_token(self, node: str) -> str:
        """What ``node`` announces on /qsdc/ready: ``node@run_id``."""
        return f"{node}@{self.run_id}"

    def load_scenario(self) -> Scenario:
        """The plan's scenario with the plan's settings applied (as every process of the run loads it)."""
        return load_scenario(self.scenario, self.settings)

    def with_ros(self, **changes: Any) -> RunPlan:
        """A copy with ROS settings changed (e.g. the domain id a launcher chose)."""
        return replace(self, ros=replace(self.ros, **changes))

    # --- YAML ---------------------------------------------------------------------------
    def to_dict(self) -> dict[str, Any]:
        """The plan as plain data, in the layout of the YAML file."""
        def node_dict(n: NodeSpec) -> dict:
            out: dict[str, Any] = {"role": n.role}
            if n.der_id is not None:
                out["der_id"] = n.der_id
            if n.file is not None:
                out["file"] = n.file
            if n.intercept_resend:
                out.update(intercept_resend=True, attacker=n.attacker or "measure")
                if n.links:
                    out["links"] = [str(link) for link in n.links]
                if n.fraction != 1.0:
                    out["fraction"] = n.fraction
            if n.foxglove is not None:
                out["foxglove"] = n.foxglove
            if n.attack is not None:
                out.update(attack=n.attack, link=str(n.link))
                if n.value is not None:
                    out["value"] = n.value
            return out

        def topic_dict(t: TopicSpec) -> dict:
            out: dict[str, Any] = {"type": t.type, "qos": t.qos, "kind": t.kind}
            if t.der is not None:
                out["der"] = t.der
            if t.link is not None:
                out["link"] = str(t.link)
            out.update(writers=list(t.writers), readers=list(t.readers))
            return out

        ros: dict[str, Any] = {"domain_id": self.ros.domain_id, "discovery": self.ros.discovery,
                               "executor": self.ros.executor, "lifecycle": self.ros.lifecycle}
        if self.ros.peers:
            ros["peers"] = list(self.ros.peers)
        return {
            "version": VERSION,
            "run_id": self.run_id,
            "scenario": self.scenario,
            "controller": self.controller,
            "settings": dict(self.settings),
            "ros": ros,
            "lockstep": {"timeout": self.lockstep.timeout, "neighbour_timeout": self.lockstep.neighbour_timeout,
                         "startup_timeout": self.lockstep.startup_timeout, "realtime": self.lockstep.realtime},
            "keystore": self.keystore,
            "output": self.output,
            "hosts": {h.name: ({"address": h.address} if h.address else {}) for h in self.hosts.values()},
            "processes": {p.name: {"host": p.host, "nodes": list(p.nodes)} for p in self.processes.values()},
            "nodes": {n.name: node_dict(n) for n in self.nodes.values()},
            "topics": {t.name: topic_dict(t) for t in self.topics.values()},
        }

    def dumps(self) -> str:
        """The plan as YAML text (with a header comment saying what it is)."""
        head = (f"# qsdc run plan: {self.scenario} with {self.controller}, {len(self.ders())} DER nodes in "
                f"{len(self.processes)} processes on {len(self.hosts)} host(s).\n"
                "# Run it with `qsdc run --plan FILE` (one host) or `qsdc host --plan FILE --name HOST` (each host).\n")
        data = self.to_dict()
        # one line per host, process, node and topic: a 15-DER plan stays readable and diffable
        per_line = ("hosts", "processes", "nodes", "topics")
        text = yaml.safe_dump({k: v for k, v in data.items() if k not in per_line}, sort_keys=False,
                              default_flow_style=None, width=120)
        for key in per_line:
            text += f"{key}:\n"
            for name, value in data[key].items():
                entry = yaml.safe_dump({name: value}, sort_keys=False, default_flow_style=True, width=10 ** 6)
                text += "  " + entry.strip()[1:-1] + "\n"
        return head + text

    def save(self, path: str | os.PathLike[str]) -> Path:
        """Write the YAML form to ``path``; returns the path."""
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(self.dumps())
        return path


def _section(data: Any, source: str, key: str) -> Section:
    try:
        return Section(data, source, key)
    except ScenarioError as exc:
        raise PlanError(exc.source, exc.key, exc.problem) from None


def _names(section: Section, key: str, known: Collection[str], what: str) -> tuple[str, ...]:
    value = section.raw(key)
    if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
        raise PlanError(section.source, section.key(key), f"expected a list of {what} names, got {value!r}")
    unknown = [v for v in value if v not in known]
    if unknown:
        raise PlanError(section.source, section.key(key), f"unknown {what} {', '.join(unknown)}")
    return tuple(value)


def _choice(section: Section, key: str, choices: Collection[object], default: Any = MISSING) -> Any:
    value = section.raw(key, default)
    if value not in choices:
        raise PlanError(section.source, section.key(key), f"{value!r} is not one of {', '.join(map(str, choices))}")
    return value


def _number(section: Section, key: str, default: float) -> float:
    value = section.raw(key, default)
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not 0 < value < math.inf:
        raise PlanError(section.source, section.key(key), f"expected a positive number of seconds, got {value!r}")
    return float(value)


def _text(section: Section, key: str, default: str | None = None) -> str | None:
    """``key`` as text (``default`` when absent or null); PlanError when it is something else."""
    value = section.raw(key, None)
    if value is None:
        return default
    if not isinstance(value, str) or not value:
        raise PlanError(section.source, section.key(key), f"expected text, got {value!r}")
    return value


def _link(section: Section, key: str) -> Link:
    try:
        return Link.parse(section.raw(key))
    except ValueError as exc:
        raise PlanError(section.source, section.key(key), str(exc)) from None


def plan_from_dict(data: Any, source: str = "<plan>") -> RunPlan:
    """Check and read plain plan data (as :meth:`RunPlan.to_dict` writes it).

    Raises
    ------
    PlanError
        Naming the file and the key of the first defect: unknown keys, a node in no process
        or in two, a topic naming an unknown node, a process on an unknown host, ...
    """
    try:
        return _plan_from_dict(data, source)
    except PlanError:
        raise
    except ScenarioError as exc:  # from Section's accessors
        raise PlanError(exc.source, exc.key, exc.problem) from None


def _plan_from_dict(data: Any, source: str) -> RunPlan:
    """The plan in ``data``, read section by section in the order a defect is reported: the top keys, ``ros``,
    ``lockstep``, ``hosts``, ``processes``, ``nodes``, ``topics``, then ``scenario`` to ``output``."""
    top = _section(data if data is not None else {}, source, "")
    top.unknown_keys({"version", "run_id", "scenario", "controller", "settings", "ros", "lockstep", "keystore",
                      "output", "hosts", "processes", "nodes", "topics"})
    if top.raw("version") != VERSION:
        raise PlanError(source, "version", f"this qsdc reads plan version {VERSION}, got {top.raw('version')!r}")
    run_id = _read_run_id(top, source)
    settings = _read_settings(top, source)
    ros = _read_ros(_section(top.raw("ros", {}) or {}, source, "ros"), source)
    lockstep = _read_lockstep(_section(top.raw("lockstep", {}) or {}, source, "lockstep"), source)
    hosts = _read_hosts(_section(top.raw("hosts"), source, "hosts"), source)
    nodes_s = _section(top.raw("nodes"), source, "nodes")
    processes, home = _read_processes(_section(top.raw("processes"), source, "processes"), nodes_s.data, hosts,
                                      source)
    nodes = _read_nodes(nodes_s, home, source)
    topics = _read_topics(_section(top.raw("topics"), source, "topics"), nodes, source)
    return RunPlan(run_id=run_id, scenario=str(top.raw("scenario")), controller=str(top.raw("controller")),
                   settings=settings, ros=ros, lockstep=lockstep, hosts=hosts, processes=processes, nodes=nodes,
                   topics=topics, keystore=_text(top, "keystore"), output=_text(top, "output"), source=source)


def _read_run_id(top: Section, source: str) -> str:
    """The plan's ``run_id``: letters, digits, - and _ (a number is read as its digits)."""
    run_id = top.raw("run_id")
    if isinstance(run_id, bool) or not isinstance(run_id, (str, int)) or not re.fullmatch(r"[\w-]+", str(run_id)):
        raise PlanError(source, "run_id", f"a run id is letters, digits, - and _, got {run_id!r}")
    return str(run_id)


def _read_settings(top: Section, source: str) -> dict[str, str]:
    """The plan's ``settings`` (``--set`` values), key and value as text; {} when absent."""
    settings = top.raw("settings", {}) or {}
    if not isinstance(settings, dict) or not all(isinstance(v, (str, int, float)) for v in settings.values()):
        raise PlanError(source, "settings", f"expected a mapping of KEY: VALUE (as for --set), got {settings!r}")
    return {str(k): str(v) for k, v in settings.items()}


def _read_ros(ros_s: Section, source: str) -> RosSettings:
    """The ``ros`` section: domain id (0-101 or null), discovery and its peers, executor, lifecycle."""
    ros_s.unknown_keys({"domain_id", "discovery", "peers", "executor", "lifecycle"})
    domain_id = ros_s.raw("domain_id", None)
    if domain_id is not None and (isinstance(domain_id, bool) or not isinstance(domain_id, int)
                                  or not 0 <= domain_id <= 101):
        raise PlanError(source, "ros.domain_id",
                        f"a ROS domain id is 0-101 (or null: pick a free one), got {domain_id!r}")
    peers = ros_s.raw("peers", []) or []
    if not isinstance(peers, list) or not all(isinstance(p, str) for p in peers):
        raise PlanError(source, "ros.peers", f"expected a list of addresses, got {peers!r}")
    lifecycle = ros_s.raw("lifecycle", DEFAULTS.lifecycle)
    if not isinstance(lifecycle, bool):
        raise PlanError(source, "ros.lifecycle", f"expected true or false, got {lifecycle!r}")
    ros = RosSettings(domain_id, _choice(ros_s, "discovery", DISCOVERY, "localhost"), tuple(peers),
                      _choice(ros_s, "executor", EXECUTORS, DEFAULTS.executor), lifecycle)
    if ros.discovery == "peers" and not ros.peers:
        raise PlanError(source, "ros.peers", "discovery 'peers' needs the peers' addresses")
    return ros


def _read_lockstep(ls: Section, source: str) -> LockstepSettings:
    """The ``lockstep`` section: the timeouts (s, positive) and ``realtime``, each defaulting to PlanOptions'."""
    ls.unknown_keys({"timeout", "neighbour_timeout", "startup_timeout", "realtime"})
    realtime = ls.raw("realtime", DEFAULTS.realtime)
    if not isinstance(realtime, bool):
        raise PlanError(source, "lockstep.realtime", f"expected true or false, got {realtime!r}")
    timeout, neighbour_timeout, startup_timeout = (_number(ls, key, getattr(DEFAULTS, key))
                                                   for key in ("timeout", "neighbour_timeout", "startup_timeout"))
    return LockstepSettings(timeout, neighbour_timeout, startup_timeout, realtime)


def _read_hosts(hosts_s: Section, source: str) -> dict[str, HostSpec]:
    """The ``hosts`` section, name -> :class:`HostSpec`: at least one, each with an optional address."""
    hosts = {}
    for name in hosts_s.data:
        h = _section(hosts_s.data[name] or {}, source, hosts_s.key(name))
        h.unknown_keys({"address"})
        address = h.raw("address", None)
        hosts[str(name)] = HostSpec(str(name), None if address is None else str(address))
    if not hosts:
        raise PlanError(source, "hosts", "a plan needs at least one host")
    return hosts


def _read_processes(procs_s: Section, node_names: Collection[str], hosts: dict, source: str
                    ) -> tuple[dict, dict[str, str]]:
    """The ``processes`` section: each process on a host of ``hosts``, with at least one node of ``node_names``,
    none held by another.

    Returns
    -------
    processes : dict of str to ProcessSpec
        By name, in the file's order.
    home : dict of str to str
        Node -> the process that holds it.
    """
    home: dict[str, str] = {}
    processes = {}
    for name in procs_s.data:
        p = _section(procs_s.data[name], source, procs_s.key(name))
        p.unknown_keys({"host", "nodes"})
        host = p.raw("host")
        if not isinstance(host, str) or host not in hosts:
            raise PlanError(source, p.key("host"), f"unknown host {host!r}; the plan has: {', '.join(hosts)}")
        members = _names(p, "nodes", node_names, "node")
        if not members:
            raise PlanError(source, p.key("nodes"), "a process hosts at least one node")
        for n in members:
            if n in home:
                raise PlanError(source, p.key("nodes"), f"node {n} is already in process {home[n]}")
            home[n] = str(name)
        processes[str(name)] = ProcessSpec(str(name), host, members)
    return processes, home


def _read_nodes(nodes_s: Section, home: dict[str, str], source: str) -> dict[str, NodeSpec]:
    """The ``nodes`` section, name -> :class:`NodeSpec`: each in a process (``home``), one plant, distinct DER
    ids."""
    nodes = {}
    for name in nodes_s.data:
        n = _section(nodes_s.data[name], source, nodes_s.key(name))
        n.unknown_keys({"role", "der_id", "file", "intercept_resend", "attacker", "links", "fraction", "attack", "link",
                        "value", "foxglove"})
        role = _choice(n, "role", ROLES)
        if name not in home:
            raise PlanError(source, n.key("role"), f"node {name} is in no process")
        spec = {"name": str(name), "role": role, "process": home[name]}
        if role == "der":
            der_id = n.raw("der_id")
            if isinstance(der_id, bool) or not isinstance(der_id, int) or der_id < 1:
                raise PlanError(source, n.key("der_id"), f"a DER id is a whole number >= 1, got {der_id!r}")
            spec["der_id"] = der_id
        if role in ("eavesdropper", "recorder"):
            spec.update(_read_recording(n, source))
        if role == "recorder" and n.has("foxglove"):
            try:
                spec["foxglove"] = parse_foxglove(n.raw("foxglove"))
            except ValueError as exc:
                raise PlanError(source, n.key("foxglove"), str(exc)) from None
        if role == "forger":
            spec.update(_read_forger(n, source))
        nodes[str(name)] = NodeSpec(**spec)
    plants = [n for n in nodes.values() if n.role == "plant"]
    if len(plants) != 1:
        raise PlanError(source, "nodes", f"a plan has exactly one plant node, this one has {len(plants)}")
    ders = [n.der_id for n in nodes.values() if n.role == "der"]
    if len(set(ders)) != len(ders):
        raise PlanError(source, "nodes", "two nodes claim the same der_id")
    return nodes


def _read_recording(n: Section, source: str) -> dict:
    """The fields of an eavesdropper or recorder node: its bag ``file`` and, for intercept-resend, the
    ``attacker``, the attacked ``links`` and the ``fraction`` of their packets (in (0, 1])."""
    spec = {"file": n.raw("file")}
    if not isinstance(spec["file"], str) or not re.fullmatch(r"[\w.-]+", spec["file"]) or spec["file"] in (".", ".."):
        raise PlanError(source, n.key("file"), f"a recording is a name in the run's output folder (letters, "
                                               f"digits, '.', '-', '_'), got {spec['file']!r}")
    spec["intercept_resend"] = bool(n.raw("intercept_resend", False))
    if spec["intercept_resend"]:
        spec["attacker"] = _choice(n, "attacker", INTERCEPT_ATTACKERS, "measure")
        links = n.raw("links", []) or []
        if not isinstance(links, list):
            raise PlanError(source, n.key("links"), f"expected a list of links I>J, got {links!r}")
        try:
            spec["links"] = tuple(Link.parse(x) for x in links)
        except ValueError as exc:
            raise PlanError(source, n.key("links"), str(exc)) from None
        fraction = n.raw("fraction", 1.0)
        if isinstance(fraction, bool) or not isinstance(fraction, (int, float)) or not 0 < fraction <= 1:
            raise PlanError(source, n.key("fraction"), f"the attacked share of packets lies in (0, 1], got "
                                                       f"{fraction!r}")
        spec["fraction"] = float(fraction)
    return spec


def _read_forger(n: Section, source: str) -> dict:
    """The fields of a forger node: its ``attack``, ``link`` and ``value`` (phase in rad, or lag in steps)."""
    value = n.raw("value", None)
    if value is not None and (isinstance(value, bool) or not isinstance(value, (int, float))
                              or not math.isfinite(value)):
        raise PlanError(source, n.key("value"), f"expected a number (phase in rad, or lag in steps), got "
                                                f"{value!r}")
    return {"attack": _choice(n, "attack", ATTACKS), "link": _link(n, "link"), "value": value}


def _read_topics(topics_s: Section, nodes: dict, source: str) -> dict[str, TopicSpec]:
    """The ``topics`` section, name -> :class:`TopicSpec`; its writers and readers are nodes of ``nodes``."""
    topics = {}
    for name in topics_s.data:
        t = _section(topics_s.data[name], source, topics_s.key(name))
        t.unknown_keys({"type", "qos", "kind", "der", "link", "writers", "readers"})
        kind = _choice(t, "kind", TOPIC_KINDS)
        der = t.raw("der", None)
        if der is not None and (isinstance(der, bool) or not isinstance(der, int)):
            raise PlanError(source, t.key("der"), f"a DER id is a whole number, got {der!r}")
        topics[str(name)] = TopicSpec(
            str(name), _text(t, "type", "") or "", _choice(t, "qos", QOS_NAMES, "lockstep"), kind,
            _names(t, "writers", nodes, "node"), _names(t, "readers", nodes, "node"),
            der=der, link=_link(t, "link") if t.has("link") else None)
    return topics


def load_plan(path: str | os.PathLike[str]) -> RunPlan:
    """Read and check a plan file; PlanError naming the file and key of any defect.

    This checks the plan in itself; :func:`qsdc_ros.plan.check_plan` checks it against its scenario.
    """
    try:
        data = load_yaml(path, "plan")
    except ScenarioError as exc:
        raise PlanError(exc.source, exc.key, exc.problem) from None
    return plan_from_dict(data, str(path))
