"""Building a run plan from a scenario and the options of ``qsdc plan`` / ``qsdc run --engine ros``. No ROS."""

from __future__ import annotations

import random
import re
import secrets
from collections.abc import Collection, Iterable, Sequence
from dataclasses import dataclass
from typing import Any

from ..control.registry import ControllerKind, controller_kind
from ..engine.factory import UnsupportedController, build_plant, check_controller
from ..kme.config import KmeFile
from ..otp.keyring import check_otp
from ..scenario.loader import Scenario, load_scenario
from ..schema.errors import ScenarioError
from ..schema.graph import parse_links
from ..schema.quantities import parse_number
from ..schema.reader import id_ranges
from ..security.keystore import Keystore
from .model import (
    ATTACKS,
    DISCOVERY,
    EXECUTORS,
    INTERCEPT_ATTACKERS,
    HostSpec,
    Link,
    LockstepSettings,
    NodeSpec,
    PlanError,
    ProcessSpec,
    RosSettings,
    RunPlan,
    TopicSpec,
    parse_foxglove,
)
from .options import DEFAULTS, PlanOptions
from .topics import MESSAGE_TYPES, TYPES_OF_KIND, RunShape, instances, members

#: the recording (a rosbag2 bag directory, relative to the output folder) each recorder role writes
FILES = {"eavesdropper": "eve", "recorder": "run"}


@dataclass(frozen=True)
class Attack:
    """False data injection on one link: ``forge`` (phase in rad) or ``replay`` (lag in steps)."""

    kind: str
    link: Link
    value: float | None = None

    @classmethod
    def parse(cls, text: str) -> Attack:
        """``forge:1>2:0.3`` or ``replay:1>2:50``; ValueError naming the form otherwise."""
        parts = text.split(":")
        if len(parts) not in (2, 3) or parts[0] not in ATTACKS or ">" not in parts[1]:
            raise ValueError(f"an attack is forge:I>J[:PHASE] or replay:I>J[:LAG], got {text!r}")
        replay = parts[0] == "replay"
        try:  # a phase is any angle; a lag is whole steps back
            value = parse_number(parts[2], whole=replay, low=1 if replay else None) \
                if len(parts) == 3 and parts[2] else None
        except ValueError as exc:
            raise ValueError(f"the {'lag' if replay else 'phase'} of attack {text!r}: {exc}") from None
        return cls(parts[0], Link.parse(parts[1]), value)


def parse_host(text: str) -> tuple[str, str | None, list[str]]:
    """``A=plant,recorder`` or ``B@198.18.0.2=der1-8`` -> (name, address or None, node patterns)."""
    if "=" not in text:
        raise ValueError(f"a host is NAME[@ADDRESS]=NODES, e.g. B=der1-8,eavesdropper; got {text!r}")
    head, body = text.split("=", 1)
    name, _, address = head.partition("@")
    if not re.fullmatch(r"[A-Za-z0-9_-]+", name):
        raise ValueError(f"a host or process name is letters, digits, - and _; got {name!r}")
    return name, address or None, [p.strip() for p in body.split(",") if p.strip()]


def parse_discovery(text: str) -> tuple[str, tuple[str, ...]]:
    """``localhost``, ``subnet`` or ``peers:ADDR;ADDR`` -> (mode, peers)."""
    mode, _, rest = text.partition(":")
    if mode not in DISCOVERY:
        raise ValueError(f"discovery is localhost, subnet or peers:ADDR;ADDR; got {text!r}")
    peers = tuple(p.strip() for p in rest.replace(",", ";").split(";") if p.strip())
    if mode == "peers" and not peers:
        raise ValueError("discovery peers: needs the addresses, e.g. peers:198.18.0.1;198.18.0.2")
    if mode != "peers" and peers:
        raise ValueError(f"only discovery 'peers' takes addresses, got {text!r}")
    return mode, peers


def _expand(pattern: str, present: list[str], ids: list[int]) -> list[str]:
    """Node names a host pattern means: ``plant``, ``der3``, ``der1-8`` (a range of DER ids)."""
    m = re.fullmatch(r"der(\d+)-(\d+)", pattern)
    if m:
        lo, hi = int(m.group(1)), int(m.group(2))
        chosen = [f"der{i}" for i in ids if lo <= i <= hi]
        if not chosen:
            raise ValueError(f"no DER in {pattern!r}; the DERs are {ids[0]}-{ids[-1]}")
        return chosen
    if pattern not in present:
        raise ValueError(f"no node {pattern!r} in this run; nodes: {', '.join(present[:6])}"
                         + (", ..." if len(present) > 6 else ""))
    return [pattern]


@dataclass(frozen=True)
class _Choices:
    """What a plan's options choose, checked against the scenario and parsed.

    Attributes
    ----------
    directed : list of (int, int)
        Every directed link of the communication graph, sorted.
    tapped : set of (int, int)
        The links the eavesdropper taps (none without an eavesdropper, or for a controller without links).
    attack : Attack or None
        The forger's attack.
    attacked : tuple of Link
        With intercept-resend: the links attacked (empty: every link).
    foxglove : str or None
        The recorder's live view, ``HOST:PORT``.
    """

    directed: list
    tapped: set
    attack: Attack | None
    attacked: tuple = ()
    foxglove: str | None = None


def _refuse(option: str, problem: str) -> PlanError:
    """The error of an option (or scenario) that does not fit: one line, ``OPTION: PROBLEM``."""
    return PlanError(option, "", problem)


def build_plan(scenario: str, controller: str | None = None, settings: dict[str, str] | None = None,
               options: PlanOptions = DEFAULTS, **changes: Any) -> RunPlan:
    """The plan of a ROS run of ``scenario``.

    Parameters
    ----------
    scenario : str
        Scenario name or .yaml path, as every process will load it.
    controller : str, optional
        A registered controller (default: the scenario's first).
    settings : dict of str to str
        ``--set`` values.
    options : PlanOptions
        Processes, hosts, attacks and timing (default: :data:`~qsdc_ros.plan.options.DEFAULTS`).
    **changes
        Fields of :class:`~qsdc_ros.plan.options.PlanOptions` to change in ``options``, e.g.
        ``ders_per_process=5``; an unknown name is a TypeError.

    Raises
    ------
    PlanError
        For any option that does not fit the scenario (unknown link or node, bad host list, ...).
    """
    o = options.with_changes(**changes) if changes else options
    sc = load_scenario(scenario, settings or {})
    if sc.model not in ("phase", "ac", "dc"):
        raise _refuse(scenario, f"{sc.name} is not time-stepped; it has no ROS run")
    controller = controller or sc.controllers[0]
    check_controller(sc, controller)
    kind = controller_kind(controller)
    chosen = _check_options(o, sc.communication_edges, controller, kind)
    etsi014 = _check_key_source(sc, controller, kind)
    roles = _node_roles(sc.der_ids, o, chosen, own_kme=etsi014 and not sc.run_settings.kme)
    hosts, home, ros = _place_on_hosts(o, list(roles), sc.der_ids)
    processes = _processes(o, roles, hosts, home, sc.der_ids)
    shape = RunShape(
        ders={i: f"der{i}" for i in sc.der_ids}, nodes=tuple(roles), process_heads=run_end_readers(processes),
        links=tuple(chosen.directed), tapped=frozenset(chosen.tapped),
        attacked=(chosen.attack.link.source, chosen.attack.link.destination) if chosen.attack else None,
        link_kind=kind.link, keyed=kind.keyed, bb84=kind.keyed and sc.run_settings.link_keys == "bb84",
        intercept_resend=o.intercept_resend, pluggable=o.lifecycle and sc.model in ("ac", "dc"), etsi014=etsi014)
    return RunPlan(
        run_id=o.run_id or secrets.token_hex(4), scenario=scenario, controller=controller,
        settings={k: str(v) for k, v in (settings or {}).items()}, ros=ros,
        lockstep=LockstepSettings(o.timeout, o.neighbour_timeout, o.startup_timeout, o.realtime),
        hosts=hosts, processes=processes, nodes=_node_specs(o, roles, processes, chosen),
        topics={t.name: t for t in plan_topics(shape)}, keystore=o.keystore, output=o.output)


def _check_options(o: PlanOptions, edges: Sequence[tuple[int, int]], controller: str, kind: ControllerKind) -> _Choices:
    """The options of ``o`` that do not place nodes, checked and parsed: processes, links, attacks, keys, live view.

    Parameters
    ----------
    o : PlanOptions
    edges : list of (int, int)
        The scenario's communication graph (undirected edges).
    controller : str
        The run's controller, of kind ``kind`` (a :class:`~qsdc_ros.control.registry.ControllerKind`).

    Raises
    ------
    PlanError
        Naming the first option that does not fit.
    """
    if o.ders_per_process < 1:
        raise _refuse("--ders-per-process", f"must be >= 1, got {o.ders_per_process}")
    if o.executor not in EXECUTORS:
        raise _refuse("--executor", f"{o.executor!r} is not one of {', '.join(EXECUTORS)}")
    directed = sorted({(i, j) for i, j in edges} | {(j, i) for i, j in edges})
    try:
        tapped = set(parse_links(o.links, edges) or directed) if o.eavesdropper and kind.link else set()
    except ValueError as exc:
        raise _refuse("--links", str(exc)) from None
    attack = _check_attack(o.attack, directed, controller, kind)
    attacked = _check_intercept_resend(o, edges, controller, kind, attack) if o.intercept_resend else ()
    if o.keystore is not None:
        _check_keystore(o.keystore, directed if kind.link else [], "--keystore", "")
    foxglove = o.foxglove
    if foxglove is not None:
        if not o.recorder:
            raise _refuse("--foxglove", "the live view is served by the run recorder; drop --no-recorder")
        try:
            foxglove = parse_foxglove(foxglove)
        except ValueError as exc:
            raise _refuse("--foxglove", str(exc)) from None
    return _Choices(directed, tapped, attack, attacked, foxglove)


def _check_attack(text: str | None, directed: Collection[tuple[int, int]], controller: str, kind: ControllerKind
                  ) -> Attack | None:
    """The forger's attack ``--attack`` (None: no forger), on a link of ``directed``, for quantum links only."""
    try:
        attack = Attack.parse(text) if text else None
    except ValueError as exc:
        raise _refuse("--attack", str(exc)) from None
    if attack and (attack.link.source, attack.link.destination) not in directed:
        raise _refuse("--attack", f"no link {attack.link} in the communication graph")
    if attack and kind.link != "quantum":
        raise _refuse("--attack", f"the forger injects channel packets; {controller} has no quantum links")
    return attack


def _check_intercept_resend(o: PlanOptions, edges: Sequence[tuple[int, int]], controller: str, kind: ControllerKind,
                            attack: Attack | None) -> tuple[Link, ...]:
    """The links intercept-resend attacks (``--intercept-links``; empty: every link), its other options checked.

    Intercept-resend needs quantum links, the eavesdropper on every link and no forger; ``--attacker`` and
    ``--fraction`` must be among their values.
    """
    if kind.link != "quantum":
        raise _refuse("--intercept-resend", f"intercept-resend needs quantum links; {controller} has none")
    if not o.eavesdropper or o.links:
        raise _refuse("--intercept-resend", "intercept-resend needs the eavesdropper on every link")
    if attack:
        raise _refuse("--intercept-resend", "choose one attack: intercept-resend or a forger")
    if o.attacker not in INTERCEPT_ATTACKERS:
        raise _refuse("--attacker", f"{o.attacker!r} is not one of {', '.join(INTERCEPT_ATTACKERS)}")
    if not 0 < o.fraction <= 1:
        raise _refuse("--fraction", f"the attacked share of packets lies in (0, 1], got {o.fraction}")
    try:
        return tuple(Link(i, j) for i, j in parse_links(o.intercept_links, edges) or ())
    except ValueError as exc:
        raise _refuse("--intercept-links", str(exc)) from None


def _check_key_source(sc: Scenario, controller: str, kind: ControllerKind) -> bool:
    """True when the run's keys come from a key manager (``key_source = etsi014``); PlanError where they cannot."""
    s = sc.run_settings
    if s.key_source != "etsi014":
        return False
    if not (kind.keyed and s.key_mode == "otp"):
        raise _refuse("key_source", f"etsi014 fills the one-time-pad pools of qsdc-keyed; {controller} with "
                                    f"key_mode={s.key_mode} takes no such keys (--controller qsdc-keyed --set "
                                    "key_mode=otp)")
    check_otp(sc)  # kme_key_bits whole bytes, no key relay, ...: refused now, not by each process
    if s.kme:  # every DER's URL and certificate named: checked now, not in each process
        KmeFile.load(s.kme, [f"der{i}" for i in sc.der_ids])
    return True


def _node_roles(ids: Iterable[int], o: PlanOptions, chosen: _Choices, own_kme: bool = False) -> dict[str, str]:
    """Node name -> role of every node of the run, in plan order: the plant, the DERs in id order, then the
    eavesdropper (where it taps a link), the recorder and the forger where the options ask for them, and the
    run's own key manager (``own_kme``: ``key_source = etsi014`` without a ``kme`` file)."""
    roles = {"plant": "plant", **{f"der{i}": "der" for i in ids}}
    if chosen.tapped:
        roles["eavesdropper"] = "eavesdropper"
    if o.recorder:
        roles["recorder"] = "recorder"
    if chosen.attack:
        roles["forger"] = "forger"
    if own_kme:
        roles["kme"] = "kme"
    return roles


def _place_on_hosts(o: PlanOptions, present: list[str], ids: list[int]) -> tuple[dict, dict, RosSettings]:
    """The hosts of ``--host``, the host of every node in ``present`` and the ROS settings that reach them all.

    Returns
    -------
    hosts : dict of str to HostSpec
        In the order named; one host ``local`` by default.
    home : dict of str to str
        Node -> host name; a node no host names is on the first host.
    ros : RosSettings
        The discovery that reaches every host; for several hosts a random domain id (1-100) if none is given.

    Raises
    ------
    PlanError
        At ``--host``, ``--discovery`` or ``--domain-id``.
    """
    hosts: dict[str, HostSpec] = {}
    home: dict[str, str] = {}  # node -> host
    for text in o.hosts or ["local="]:
        try:
            name, address, patterns = parse_host(text)
            if name in hosts:
                raise ValueError(f"host {name} is named twice")
            hosts[name] = HostSpec(name, address)
            for pattern in patterns:
                for node in _expand(pattern, present, ids):
                    if node in home:
                        raise ValueError(f"node {node} is on host {home[node]} already")
                    home[node] = name
        except ValueError as exc:
            raise _refuse("--host", str(exc)) from None
    domain_id = o.domain_id
    if len(hosts) > 1 and domain_id is None:  # every host must use the same domain: ``qsdc run`` cannot pick one
        domain_id = random.SystemRandom().randrange(1, 101)
    try:
        mode, peers = parse_discovery(o.discovery or ("localhost" if len(hosts) == 1 else "subnet"))
    except ValueError as exc:
        raise _refuse("--discovery", str(exc)) from None
    if mode == "localhost" and len(hosts) > 1:
        raise _refuse("--discovery", "localhost discovery cannot reach other hosts; use subnet or peers:ADDR;ADDR")
    if domain_id is not None and not 0 <= domain_id <= 101:
        raise _refuse("--domain-id", f"a ROS domain id is 0-101, got {domain_id}")
    first_host = next(iter(hosts))
    for node in present:
        home.setdefault(node, first_host)
    return hosts, home, RosSettings(domain_id, mode, peers, o.executor, o.lifecycle)


def _processes(o: PlanOptions, roles: dict[str, str], hosts: dict, home: dict[str, str], ids: list[int]
               ) -> dict:
    """The processes of the run: those of ``--compose`` first; then, host by host, a process of its own for
    every other node but the DERs, and the DERs not composed grouped by ``ders_per_process`` in id order.

    Parameters
    ----------
    o : PlanOptions
    roles : dict of str to str
        Node -> role, every node of the run (:func:`_node_roles`).
    hosts, home : dict
        The hosts and node -> host (:func:`_place_on_hosts`).
    ids : list of int
        The DER ids.

    Returns
    -------
    dict of str to ProcessSpec
        By name: a composed process's, a node's own name, ``der3`` or ``ders1-5`` for a group of DERs.

    Raises
    ------
    PlanError
        At ``--compose``: a process that spans hosts, takes a node's name or names a node twice.
    """
    present = list(roles)
    processes: dict[str, ProcessSpec] = {}
    grouped: dict[str, str] = {}  # node -> process
    for text in o.compose or []:
        try:
            pname, _, patterns = parse_host(text)
            chosen = tuple(n for pattern in patterns for n in _expand(pattern, present, ids))
            if pname in processes or pname in present:
                raise ValueError(f"process name {pname} is taken")
            for node in chosen:
                if node in grouped:
                    raise ValueError(f"node {node} is in process {grouped[node]} already")
                grouped[node] = pname
            if len({home[n] for n in chosen}) > 1:
                raise ValueError(f"process {pname} would span hosts {sorted({home[n] for n in chosen})}")
            processes[pname] = ProcessSpec(pname, home[chosen[0]], chosen)
        except (ValueError, IndexError) as exc:
            raise _refuse("--compose", str(exc) or f"process {text!r} names no node") from None
    for host in hosts:
        for node in present:
            if roles[node] != "der" and home[node] == host and node not in grouped:
                processes[node] = ProcessSpec(node, host, (node,))
        on_host = [f"der{i}" for i in ids if home[f"der{i}"] == host and f"der{i}" not in grouped]
        for k in range(0, len(on_host), o.ders_per_process):
            group = tuple(on_host[k:k + o.ders_per_process])
            pname = group[0] if len(group) == 1 else f"ders{group[0][3:]}-{group[-1][3:]}"
            processes[pname] = ProcessSpec(pname, host, group)
    return processes


def _node_specs(o: PlanOptions, roles: dict[str, str], processes: dict, chosen: _Choices) -> dict[str, NodeSpec]:
    """Every node of the run with its role and process, and what its role takes from the options: a DER its id,
    a recorder its bag (and live view), the eavesdropper its intercept-resend attack, the forger its attack."""
    process_of = {n: p.name for p in processes.values() for n in p.nodes}
    nodes = {}
    for node, role in roles.items():
        spec = {"name": node, "role": role, "process": process_of[node]}
        if role == "der":
            spec["der_id"] = int(node[3:])
        if role in FILES:
            spec["file"] = FILES[role]
            if o.intercept_resend and role == "eavesdropper":
                spec.update(intercept_resend=True, attacker=o.attacker, links=chosen.attacked,
                            fraction=float(o.fraction))
        if role == "forger":
            assert chosen.attack is not None  # _node_roles gives a forger only with an attack
            spec.update(attack=chosen.attack.kind, link=chosen.attack.link, value=chosen.attack.value)
        if role == "recorder" and chosen.foxglove is not None:
            spec["foxglove"] = chosen.foxglove
        nodes[node] = NodeSpec(**spec)
    return nodes


def run_end_readers(processes: dict) -> tuple[str, ...]:
    """The readers of the run's end: the first node of every process that does not host the plant."""
    return tuple(p.nodes[0] for p in processes.values() if "plant" not in p.nodes)


def _link(i: int | None, j: int | None) -> Link:
    """The link of a per-link topic instance (:func:`~.topics.instances` gives both ends)."""
    if i is None or j is None:
        raise ValueError(f"a per-link topic needs both ends, got ({i}, {j})")
    return Link(i, j)


def plan_topics(shape: RunShape) -> list[TopicSpec]:
    """Every topic of a run of ``shape`` with its writers and readers, as the catalogue (:mod:`.topics`) says."""
    return [TopicSpec(entry.name(i, j), entry.type, entry.qos, entry.kind, members(entry.writers, shape, i, j),
                      members(entry.readers, shape, i, j), der=i if entry.scope == "der" else None,
                      link=_link(i, j) if entry.scope == "link" else None)
            for entry, i, j in instances(shape)]


def _check_keystore(path: str, links: Iterable[tuple[int, int]], source: str, key: str) -> None:
    """Refuse (PlanError at ``source`` and ``key``) a keystore that does not load or lacks a key of ``links``."""
    try:
        keystore = Keystore.load(path)
    except ScenarioError as exc:
        raise PlanError(source, key, str(exc)) from None
    missing = [f"{i}>{j}" for i, j in links if (i, j) not in keystore.keys]
    if missing:
        raise PlanError(source, key, f"{path} has no key for link {', '.join(missing[:5])}"
                                     + (f" and {len(missing) - 5} more" if len(missing) > 5 else ""))


def check_plan(plan: RunPlan) -> Scenario:
    """Check a plan against its scenario, as every process of the run would, before any is started.

    :func:`~qsdc_ros.plan.model.load_plan` checks a plan in itself; this loads its scenario with its settings
    and builds the plant, and checks the controller, the DER nodes, the topics' DERs, links and types, the
    attacked links and the keystore against them.

    Returns
    -------
    Scenario
        The plan's scenario, its settings applied.

    Raises
    ------
    PlanError
        Naming the plan file and the key (``scenario``, ``settings.dt``, ``nodes``, ``topics.NAME``, ...), and
        the scenario file and its key when the scenario is what is broken; on one line.
    """
    source = plan.source
    try:
        sc = load_scenario(plan.scenario, plan.settings)
    except ScenarioError as exc:
        if exc.source == "--set":
            raise PlanError(source, f"settings.{exc.key}" if exc.key else "settings", exc.problem) from None
        raise PlanError(source, "scenario", str(exc)) from None
    if sc.model not in ("phase", "ac", "dc"):
        raise PlanError(source, "scenario", f"{sc.name} is not time-stepped; it has no ROS run")
    try:
        check_controller(sc, plan.controller)
        build_plant(sc, plan.controller)  # a parameter file whose grid has no steady state fails here
    except UnsupportedController as exc:
        raise PlanError(source, "controller", str(exc)) from None
    except ScenarioError as exc:
        raise PlanError(source, "scenario", str(exc)) from None
    ids = sc.der_ids
    planned = sorted(plan.ders())
    if planned != ids:
        missing, extra = sorted(set(ids) - set(planned)), sorted(set(planned) - set(ids))
        raise PlanError(source, "nodes", f"the DER nodes must be those of {sc.name}, DERs {id_ranges(ids)}; "
                                         + (f"none for {id_ranges(missing)}" if missing else "")
                                         + ("; " if missing and extra else "")
                                         + (f"{id_ranges(extra)} not in it" if extra else ""))
    edges = sc.communication_edges
    directed = {(i, j) for i, j in edges} | {(j, i) for i, j in edges}
    for topic in plan.topics.values():
        where = f"topics.{topic.name}"
        if topic.type not in MESSAGE_TYPES:
            raise PlanError(source, where, f"unknown message type {topic.type!r}; known: {', '.join(MESSAGE_TYPES)}")
        if topic.type not in TYPES_OF_KIND[topic.kind]:  # the nodes take the type they decode from the plan
            raise PlanError(source, where, f"a {topic.kind} topic carries {' or '.join(TYPES_OF_KIND[topic.kind])}, "
                                           f"not {topic.type}")
        if topic.der is not None and topic.der not in ids:
            raise PlanError(source, where, f"no DER {topic.der} in {sc.name}; the DERs are {id_ranges(ids)}")
        if topic.link is not None and (topic.link.source, topic.link.destination) not in directed:
            raise PlanError(source, where, f"no link {topic.link} in the communication graph of {sc.name}")
    for node in plan.nodes.values():
        for link in node.links + ((node.link,) if node.link else ()):
            if (link.source, link.destination) not in directed:
                raise PlanError(source, f"nodes.{node.name}", f"no link {link} in the communication graph of "
                                                              f"{sc.name}")
    if plan.keystore is not None:
        _check_keystore(plan.keystore, sorted(directed) if controller_kind(plan.controller).link else [], source,
                        "keystore")
    return sc
