"""``qsdc kme certs DIR`` and ``qsdc kme serve SCENARIO``: the test certificates and KME file of the ETSI GS QKD
014 key manager, and the key manager itself serving a scenario's links."""

from __future__ import annotations

import argparse
import contextlib
import signal
import textwrap
import threading
import time
from collections.abc import Iterator
from pathlib import Path

from ..kme.certs import write_certs
from ..kme.config import write_kme_file
from ..kme.server import KmeServer
from ..kme.store import KeyStore, sae_id, scenario_sources
from ..scenario import load_scenario
from .arguments import add_settings, has_links, real, settings_of, whole
from .errors import UsageError

PROG = "qsdc kme"
#: the port of the KME (ETSI GS QKD 014 names none; 8014 after the standard's number)
PORT = 8014
#: what certs writes its certificates for, and serve listens on, by default
HOSTS = ("127.0.0.1", "localhost")
#: serve's default certificate folder
CERTS = Path("runs/kme")
#: seconds between serve's count lines
REPORT_EVERY_S = 60.0


def cmd_kme(args) -> int:
    """``qsdc kme certs`` or ``qsdc kme serve``."""
    wrong = [option for option, value, action in (
        ("--scenario", args.scenario, "certs"), ("--sae", args.sae, "certs"), ("--set", args.set, "serve"),
        ("--seed", args.seed, "serve"), ("--certs", args.certs, "serve"), ("--rate", args.rate, "serve"),
        ("--duration", args.duration, "serve")) if value is not None and action != args.action]
    if wrong:
        other = "serve" if args.action == "certs" else "certs"
        raise UsageError(f"{wrong[0]} is an option of {PROG} {other}, not of {PROG} {args.action}", PROG)
    return _certs(args) if args.action == "certs" else _serve(args)


def _certs(args) -> int:
    """Write the certificates and the KME file into ``args.target``."""
    if args.sae and args.scenario:
        raise UsageError("give --scenario (its DERs' SAEs) or --sae, not both", PROG)
    if args.sae:
        saes = list(args.sae)
    else:
        scenario = load_scenario(args.scenario or "three-node")
        if not has_links(scenario):
            raise UsageError(f"{scenario.name} has no DERs on a communication graph, so no SAEs to certify", PROG)
        saes = [sae_id(i) for i in scenario.der_ids]
    if args.port == 0:
        raise UsageError("--port: kme.yaml names the port the KME will listen on: 1 to 65535, not 0", PROG)
    hosts = list(args.host or HOSTS)
    folder = Path(args.target)
    try:
        write_certs(folder, saes, hosts)
    except ValueError as exc:
        raise UsageError(exc, PROG) from None
    host = hosts[0] if ":" not in hosts[0] else f"[{hosts[0]}]"
    url = f"https://{host}:{args.port}"
    kme_file = write_kme_file(folder / "kme.yaml", url, folder / "ca.crt", folder)
    print(f"wrote {folder}: ca.crt, ca.key (the test CA), kme.crt, kme.key (the KME, for {', '.join(hosts)}), "
          f"{len(saes)} SAE certificates and keys ({', '.join(saes)})")
    print(f"wrote {kme_file}: kme_url {url}, ca_cert, sae_certs (--set kme={kme_file})")
    return 0


def _serve(args) -> int:
    """Serve the scenario's links until interrupted (or ``--duration``), a line of counts a minute."""
    scenario = load_scenario(args.target, settings_of(args))
    if not has_links(scenario):
        raise UsageError(f"{scenario.name} has no DERs on a communication graph, so no links to serve", PROG)
    if args.host and len(args.host) > 1:
        raise UsageError("--host: serve listens on one address", PROG)
    host = args.host[0] if args.host else HOSTS[0]
    rate = 1.0 if args.rate is None else args.rate
    certs = Path(args.certs) if args.certs else CERTS
    start = time.monotonic()

    def clock() -> float:
        return (time.monotonic() - start) * rate

    store = KeyStore(scenario_sources(scenario), clock=clock, seed=scenario.settings.seed)
    try:
        server = KmeServer(store, host, args.port, certs)
    except FileNotFoundError as exc:
        raise UsageError(f"--certs {certs}: {exc.strerror}", PROG) from None
    try:
        server.start()
    except OSError as exc:
        raise UsageError(f"cannot listen on {host}:{args.port}: {exc.strerror or exc}", PROG) from None
    print(f"KME serving {len(store.sources)} links of {scenario.name} at {server.url} (mutual TLS, certificates "
          f"in {certs}; simulated time = {rate:g} x wall-clock); Ctrl-C stops", flush=True)
    try:
        with _stopped_by_signals():
            _wait(store, clock, args.duration)
    except KeyboardInterrupt:
        pass
    finally:
        server.stop()
    print(f"KME stopped at t = {clock():.1f} s: {store.summary()}", flush=True)
    return 0


@contextlib.contextmanager
def _stopped_by_signals() -> Iterator[None]:
    """SIGINT and SIGTERM raise KeyboardInterrupt while inside (SIGINT too when the shell started the process in
    the background, which ignores it); the handlers before are put back after."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def interrupt(signum, frame):
        raise KeyboardInterrupt

    before = {sig: signal.signal(sig, interrupt) for sig in (signal.SIGINT, signal.SIGTERM)}
    try:
        yield
    finally:
        for sig, handler in before.items():
            signal.signal(sig, handler)


def _wait(store: KeyStore, clock, duration: float | None) -> None:
    """Sleep until ``duration`` (s of wall-clock; None: for ever), printing the counts every minute."""
    began = time.monotonic()
    next_report = began + REPORT_EVERY_S
    while duration is None or time.monotonic() - began < duration:
        left = next_report - time.monotonic()
        if duration is not None:
            left = min(left, began + duration - time.monotonic())
        time.sleep(max(0.0, min(left, 1.0)))
        if time.monotonic() >= next_report:
            print(f"t = {clock():.0f} s: {store.summary()}", flush=True)
            next_report += REPORT_EVERY_S


def _kme_arguments(p) -> None:
    p.formatter_class = argparse.RawDescriptionHelpFormatter
    p.description = textwrap.fill(
        "The ETSI GS QKD 014 V1.1.1 key manager (KME): a REST API over HTTPS with mutual TLS from which the DERs "
        "(SAEs der1, der2, ...) take the key bits of their links: for link i>j the master der<i> asks for keys "
        "(enc_keys), the slave der<j> for the same keys by their IDs (dec_keys). 'certs DIR' writes a test CA, "
        "the KME's server certificate and one client certificate per SAE, and DIR/kme.yaml, the KME file of "
        "--set kme=FILE. 'serve SCENARIO' serves the bits of every link's key pool of SCENARIO (the pools of "
        "key_mode=otp, in the same order) at simulated time = wall-clock seconds since start x --rate, until "
        "Ctrl-C, with a line of counts a minute.", 88)
    p.epilog = ("Examples:\n  qsdc kme certs runs/kme\n  qsdc kme certs runs/kme --scenario ac-step-load\n"
                "  qsdc kme serve three-node --certs runs/kme\n"
                "  qsdc kme serve ac-step-load --certs runs/kme --rate 10")
    p.add_argument("action", choices=("certs", "serve"), help="certs: write the certificates; serve: run the KME")
    p.add_argument("target", metavar="DIR|SCENARIO", help="certs: the folder to write; serve: the scenario")
    p.add_argument("--scenario", help="certs: one SAE per DER of this scenario (default three-node)")
    p.add_argument("--sae", nargs="+", metavar="SAE_ID", help="certs: these SAEs instead, e.g. der1 der2")
    p.add_argument("--host", nargs="+", metavar="H",
                   help="certs: the KME's hosts, IP addresses or DNS names (default 127.0.0.1 localhost; the first "
                        "goes into kme.yaml); serve: the address to listen on (default 127.0.0.1)")
    p.add_argument("--port", type=whole(0, 65535), default=PORT,
                   help=f"certs: the port kme.yaml names; serve: the port to listen on (default {PORT}; serve 0: "
                        "a free one)")
    p.add_argument("--certs", metavar="DIR", help=f"serve: the certificate folder (default {CERTS})")
    p.add_argument("--rate", type=real(above=0), help="serve: simulated seconds per wall-clock second (default 1)")
    p.add_argument("--duration", type=real(above=0), metavar="S",
                   help="serve: stop after S wall-clock seconds (default: at Ctrl-C)")
    add_settings(p, "serve: override a setting of the scenario (key_pool_bits, seed, ...); repeatable")
    p.set_defaults(func=cmd_kme)


ARGUMENTS = {"kme": _kme_arguments}
