"""``qsdc attack``, ``qsdc intercept``, ``qsdc keys``, ``qsdc detect`` and ``qsdc keystore``: the eavesdropper's
attacks, the alarms that catch her, and the links' keys."""

from __future__ import annotations

from pathlib import Path

from ..engine.factory import check_controller
from ..eve.attacks import write_attack_report
from ..eve.capture import attack_inproc
from ..eve.detection import detection_report
from ..eve.intercept_experiment import check_intercept, intercept
from ..eve.intercept_resend import Bb84InterceptResend
from ..ros.recording.bag_dir import bag_root
from ..scenario import load_scenario
from ..scenario.loader import parse_assignments
from ..schema.graph import parse_links
from ..security.key_exchange import exchange_keys
from ..security.keystore import Keystore
from .arguments import (
    add_quiet,
    add_settings,
    controller_choices,
    duration,
    has_links,
    numbers,
    real,
    scenario_of,
    whole,
)
from .errors import UsageError
from .output import RUNS, Progress, output_dir, print_alarms, print_refusals, progress


def cmd_attack(args) -> int:
    """``qsdc attack``: the attacks on eavesdropper recordings (or ``--inproc``); the table, the files."""
    if args.inproc:
        return _attack_inproc(args)
    if not args.bags:
        raise UsageError("give eve.mcap recordings, or --inproc SCENARIO")
    from ..ros.tools.attack_io import NotAnEavesdropperRecording, attack_recordings, write_report  # qsdc_msgs

    try:
        report, notes = attack_recordings(args.bags, args.links, args.copies, args.window, args.seed)
    except (NotAnEavesdropperRecording, FileNotFoundError, ValueError) as exc:
        raise UsageError(exc) from None
    outdir = Path(args.out) if args.out else bag_root(args.bags[0]).parent / "attack"
    files = write_report(report, outdir, notes)
    print(report.markdown())
    for note in notes:
        print(f"note: {note}")
    print(f"wrote {', '.join(str(f) for f in files)}")
    return 0


def _attack_inproc(args) -> int:
    scenario = load_scenario(args.inproc, parse_assignments(args.set))  # --seed seeds the attacks, not the run
    if not has_links(scenario):
        raise UsageError(f"--inproc: {scenario.name} has no links to attack")
    controller = args.controller or scenario.controllers[0]
    check_controller(scenario, controller)
    if controller not in controller_choices(quantum_only=True):
        raise UsageError(f"--inproc attacks quantum links; {controller} has none")
    try:
        links = parse_links(args.links, scenario.communication_edges)
    except ValueError as exc:
        raise UsageError(f"--links: {exc}") from None
    report, _ = attack_inproc(scenario, controller, links, args.copies, args.window, args.seed)
    outdir = output_dir(args.out, scenario.name, controller, "attack")
    notes = [f"traffic captured in process ({scenario.name}, {controller}, seed {scenario.settings.seed})"]
    files = write_attack_report(report, outdir, notes)
    print(report.markdown())
    print(f"wrote {', '.join(str(f) for f in files)}")
    return 0


def cmd_intercept(args) -> int:
    """``qsdc intercept``: clean against attacked, the alarms, where the files are."""
    scenario = scenario_of(args)
    controller = args.controller or scenario.controllers[0]
    check_intercept(scenario, controller)
    try:
        links = parse_links(args.links, scenario.communication_edges)
    except ValueError as exc:
        raise UsageError(exc) from None
    result = intercept(scenario, controller, links, args.attacker, args.fraction,
                       None if args.quiet else (lambda label: Progress(f"{scenario.name} {controller} {label}")))
    outdir = output_dir(args.out, scenario.name, controller, "intercept")
    result.write(outdir)
    result.plot(outdir)
    print(result.markdown(), end="")
    print(f"\nEve ({args.attacker}) intercepted {result.attack['pairs_intercepted']} pairs "
          f"({args.fraction:g} of the packets on {result.as_json()['links'] if links else 'every link'}).")
    print_refusals(result.attacked.warnings)
    if result.attacked.alarms:
        print_alarms(result.attacked.alarms)
    elif scenario.settings.check_fraction:
        print("no alarm: the check pairs did not reveal her")
    else:
        print("no alarm: no check pairs (run with --controller qsdc-keyed --set check_fraction=0.1)")
    print(f"wrote {outdir}/summary.json (the attacked run, with its alarms), {outdir}/intercept.json, "
          f"plots, and the clean run in {outdir}/clean/")
    return 0


def cmd_keys(args) -> int:
    """``qsdc keys``: BB84 on every link; the table, and why a link refuses."""
    scenario = scenario_of(args)
    if not has_links(scenario):
        raise UsageError(f"{scenario.name} has no communication graph, so no links to make keys for")
    try:
        attacked = parse_links(args.intercept_resend, scenario.communication_edges) if args.intercept_resend \
            else None
    except ValueError as exc:
        raise UsageError(f"--intercept-resend: {exc}") from None
    eve = Bb84InterceptResend(attacked, seed=scenario.settings.seed) if attacked else None
    keystore = Keystore.load(args.keystore) if args.keystore else None
    report = exchange_keys(scenario, eve, keystore, progress(args, f"{scenario.name} BB84"))
    path = report.write(args.out)
    print(report.table())
    for name, r in report.results.items():
        if r.status != "ok":
            print(f"link {name} refuses to start: {r.reason}")
    ok = sum(r.status == "ok" for r in report.results.values())
    print(f"{ok} of {len(report.results)} links have a key; wrote {path} (no key material in it)")
    return 0


def cmd_detect(args) -> int:
    """``qsdc detect``: false alarms and detection delays against the check fraction; the table."""
    report = detection_report(args.fractions, args.noise, args.dt, args.trials, args.hours, args.pairs, args.seed,
                              progress(args, "detect"))
    files = report.write(args.out) + report.plot(args.out)
    print(report.markdown())
    print(f"wrote {', '.join(map(str, files))}")
    return 0


def cmd_keystore(args) -> int:
    """``qsdc keystore``: fresh per-link keys into a file."""
    scenario = scenario_of(args)
    if not has_links(scenario):
        raise UsageError(f"{scenario.name} has no communication graph, so no links to make keys for")
    edges = scenario.communication_edges
    Keystore.generate(edges).save(args.out)
    print(f"wrote {args.out}: {2 * len(edges)} link keys for {scenario.name} (keep it secret)")
    return 0


def _attack_arguments(p) -> None:
    p.description = ("Attack the channel links of eavesdropper recordings (DIR/eve): the paper's one-axis attacker, "
                     "a tomographic (sigma_x and sigma_y) attacker and a sliding-window tracking attacker; each copy "
                     "is measured once. True phases for scoring come from the run recording (DIR/run) beside each. "
                     "DAPI links are simply read.")
    p.add_argument("bags", nargs="*", metavar="BAG", help="one or more eavesdropper recordings, bag directories or "
                                                         ".mcap files (one mode each)")
    p.add_argument("--inproc", metavar="SCENARIO",
                   help="instead of recordings: run SCENARIO in process, capture its channel traffic, attack that")
    p.add_argument("--controller", choices=controller_choices(quantum_only=True), help="--inproc: the controller")
    p.add_argument("--set", action="append", metavar="KEY=VALUE", help="--inproc: override a setting")
    p.add_argument("--links", help="only these links, e.g. 1-2,3>4 (default all)")
    p.add_argument("--copies", type=whole(1), default=2000,
                   help="copies per link for the headline numbers (default 2000)")
    p.add_argument("--window", type=whole(1), default=200,
                   help="copies per window of the tracking attacker (default 200)")
    p.add_argument("--seed", type=whole(0), default=0, help="seed of the simulated measurement outcomes")
    p.add_argument("--out", metavar="DIR", help="output folder (default: attack/ beside the first BAG)")
    p.set_defaults(func=cmd_attack)


def _intercept_arguments(p) -> None:
    p.description = ("Run SCENARIO in process twice, clean and with Eve on the chosen links: 'measure' measures "
                     "each copy once (sigma_x on the first twin, sigma_y on the second) and forwards the collapsed "
                     "states; 'estimate' measures both copies with the optimal two-copy measurement and forwards two "
                     "copies of her estimate (a swap test cannot see her). With --controller qsdc-keyed and --set "
                     "check_fraction=F the receivers' check pairs and sequential tests catch her: DIR/summary.json "
                     "(the attacked run) lists the alarms. With --set link_keys=bb84 she also intercept-resends the "
                     "BB84 exchange of those links before the run (as qsdc keys --intercept-resend): they are "
                     "refused.")
    p.epilog = ("Example: qsdc intercept ac-step-load --controller qsdc-keyed --links 1>2 --attacker estimate "
                "--set check_fraction=0.1")
    p.add_argument("scenario", metavar="SCENARIO")
    p.add_argument("--controller", choices=controller_choices(quantum_only=True))
    p.add_argument("--links", help="links she sits on, e.g. 1-2,3>4 (default all)")
    p.add_argument("--fraction", type=real(above=0, high=1), default=1.0,
                   help="share of those links' packets she takes (default 1)")
    p.add_argument("--attacker", choices=["measure", "estimate"], default="measure",
                   help="measure: collapse each copy (default); estimate: resend two copies of her best estimate")
    add_settings(p)
    p.add_argument("--out", metavar="DIR", help="output folder (default runs/SCENARIO-CONTROLLER-intercept)")
    add_quiet(p)
    p.set_defaults(func=cmd_intercept)


def _keys_arguments(p) -> None:
    p.description = ("Run a BB84 exchange on every directed link of SCENARIO's communication graph in process "
                     "(random bases from each side's seeded generator, sifting and error estimation over an "
                     "authenticated classical exchange, abort above 11 % QBER, error correction, Toeplitz privacy "
                     "amplification) and write DIR/keys.json: per link qber, sifted_bits, final_bits, status (ok or "
                     "aborted). Exit status 0 either way; a link that refuses to start says why. A run with "
                     "--controller qsdc-keyed --set link_keys=bb84 runs the same exchange first (with --engine ros "
                     "over the DERs' channel topics) and writes its keys.json too.")
    p.epilog = ("Example: qsdc keys ac-step-load --intercept-resend 1>2 --set channel_noise=0.01 "
                "--out runs/keys")
    p.add_argument("scenario", metavar="SCENARIO")
    p.add_argument("--intercept-resend", metavar="LINKS",
                   help="Eve measures the exchange's qubits on these links (1-2,3>4 or all) in random bases")
    p.add_argument("--keystore", metavar="FILE",
                   help="pre-shared keys that authenticate the classical messages (default: derived from key_seed)")
    add_settings(p, "override a setting (channel_noise, bb84_qubits, seed, ...)")
    p.add_argument("--out", required=True, metavar="DIR")
    add_quiet(p)
    p.set_defaults(func=cmd_keys)


def _detect_arguments(p) -> None:
    detect_out = RUNS / "detect"
    p.description = ("For each check fraction f, one directed link through the DERs' own code (keyed pairs, check "
                     "pairs, depolarizing noise, the receiver's CUSUM): false alarms in --hours honest link-hours "
                     "and the exact rate, and the time to the alarm against both intercept-resend attackers over "
                     "--trials runs, measured and exact; also the attackers' measured check failure rates against "
                     "the bound 7/32. Writes DIR/detect.md, detect.json, detect.png.")
    p.add_argument("--fractions", type=numbers(above=0, below=1), default="0.02,0.05,0.1,0.2,0.5",
                   help="check fractions, each in (0, 1) (default 0.02,...,0.5)")
    p.add_argument("--noise", type=real(low=0, below=1), default=0.01,
                   help="depolarizing probability per qubit (default 0.01)")
    p.add_argument("--dt", type=duration, default="10 ms", help="control step (default 10 ms)")
    p.add_argument("--trials", type=whole(1), default=200, help="attacked runs per f and attacker (default 200)")
    p.add_argument("--hours", type=real(above=0), default=2.0, help="honest link-hours per f (default 2)")
    p.add_argument("--pairs", type=whole(1), default=20000, help="check pairs for the failure rates (default 20000)")
    p.add_argument("--seed", type=whole(0), default=0)
    p.add_argument("--out", default=str(detect_out), metavar="DIR", help=f"output folder (default {detect_out})")
    add_quiet(p)
    p.set_defaults(func=cmd_detect)


def _keystore_arguments(p) -> None:
    p.description = ("Write a YAML keystore with a fresh random HMAC-SHA256 key for every directed link of "
                     "SCENARIO's communication graph.")
    p.add_argument("scenario", metavar="SCENARIO")
    p.add_argument("--out", required=True, metavar="FILE")
    p.set_defaults(func=cmd_keystore, set=None, seed=None)


#: per command of this module, what gives its parser its description, arguments and function
ARGUMENTS = {"attack": _attack_arguments, "intercept": _intercept_arguments, "keys": _keys_arguments,
             "detect": _detect_arguments, "keystore": _keystore_arguments}
