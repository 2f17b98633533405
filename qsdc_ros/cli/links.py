"""``qsdc link``: each link profile's key rates, reach and QSDC photon budget per fiber length; the profiles;
how far a microgrid scenario still meets its criteria (``--reach``)."""

from __future__ import annotations

import argparse
import json
import textwrap
from pathlib import Path

from ..control.registry import controller_kind
from ..engine.link_reach import FINAL_DEVIATION, reach_study
from ..engine.secure_reach import MAX_KM, secure_reach_study
from ..engine.steady_state import EPSILON_PER_HOUR, SUPPLIES
from ..link.attempts import MISS_TARGET
from ..link.profiles import load_profiles
from ..link.report import DISTANCES_KM, link_report
from ..otp.consumption import DISTANCES_KM as CONSUMPTION_KM
from ..otp.consumption import consumption_report
from ..scenario import load_scenario
from ..scenario.loader import parse_assignments
from ..schema.quantities import QuantityError, parse_number
from ..schema.settings import AUTO, MAX_FIBER_KM, RunSettings
from .arguments import numbers, real, whole
from .errors import UsageError
from .output import Progress

#: the copies a sender may prepare per step (the setting copy_attempts, which --reach sets)
ATTEMPTS = RunSettings.setting("copy_attempts").whole_bounds


def _attempt(text: str) -> int | str:
    """One attempt count: a whole number in :data:`ATTEMPTS`, or ``auto``; ValueError saying so otherwise."""
    if text.strip() == AUTO:
        return AUTO
    try:
        return int(parse_number(text, whole=True, low=ATTEMPTS[0], high=ATTEMPTS[1]))
    except ValueError:
        raise ValueError(f"expected a whole number from {ATTEMPTS[0]} to {ATTEMPTS[1]} or {AUTO}, got "
                         f"{text.strip()!r}") from None


def _attempts_list(text: str) -> list[int | str]:
    """Attempt counts separated by commas (``1,1000,auto``), each as :func:`_attempt` takes it; at least one."""
    items = [item.strip() for item in text.split(",") if item.strip()]
    if not items:
        raise argparse.ArgumentTypeError(f"expected attempt counts separated by commas, got {text!r}")
    try:
        return [_attempt(item) for item in items]
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc) + (f" in {text!r}" if len(items) > 1 else "")) from None


def _attempt_type(text: str) -> int | str:
    try:
        return _attempt(text)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def _profiles(text: str | None) -> list[str] | None:
    if text is None:
        return None
    names, known = [n.strip() for n in text.split(",") if n.strip()], load_profiles()
    unknown = [n for n in names if n not in known]
    if unknown or not names:
        raise UsageError(f"--profiles: unknown profile {unknown[0] if unknown else text!r}; "
                         f"the profiles are {', '.join(known)}", "qsdc link")
    return names


#: the settings ``qsdc link --set`` takes: the finite-key bound's security parameters
EPSILONS = ("eps_sec", "eps_cor")


def _epsilon(assignments) -> dict[str, float]:
    """``--set eps_sec=... --set eps_cor=...`` as numbers; UsageError for another key or a value outside (0, 1)."""
    out = {}
    for key, text in parse_assignments(assignments).items():
        if key not in EPSILONS:
            raise UsageError(f"--set {key}: qsdc link takes {' and '.join(EPSILONS)} (the finite-key bound's "
                             "security parameters)", "qsdc link")
        try:
            out[key] = RunSettings.setting(key).parse(text, True)
        except QuantityError as exc:
            raise UsageError(f"--set {key}={text}: {exc}", "qsdc link") from None
    return out


def cmd_link(args) -> int:
    """``qsdc link``: the table (and ``--json``, ``--plot``), ``--list`` the profiles, or ``--reach`` a study."""
    if args.list:
        for name, profile in load_profiles().items():
            print(f"{name:<11} {profile.title}\n{'':<11} {profile.reference}")
        return 0
    profiles, epsilon = _profiles(args.profiles), _epsilon(args.set)
    if args.secure and not args.reach:
        raise UsageError("--secure: give the scenario with --reach SCENARIO", "qsdc link")
    if args.reach and args.secure:
        return _secure_reach(args, profiles, epsilon)
    if args.reach:
        return _reach(args, profiles)
    if args.consumption:
        return _consumption(args, profiles, epsilon)
    distances = args.distances or list(DISTANCES_KM)
    report = link_report(profiles, distances, dt=args.dt, shots=args.shots, optimised=args.optimised,
                         attempts=args.attempts, miss_target=args.miss_target, epsilon=epsilon)
    print(report.table())
    if args.json:
        Path(args.json).write_text(report.to_json() + "\n")
        print(f"wrote {args.json}")
    if args.plot:
        print(f"wrote {report.plot(args.plot)}")
    return 0


def _consumption(args, profiles, epsilon) -> int:
    if not args.check_fraction or round(args.check_fraction * 1024) == 0 or args.check_fraction >= 1.0:
        raise UsageError(f"--check-fraction: expected a fraction in [2^-10, 1), got {args.check_fraction:g}",
                         "qsdc link")
    if args.attempts == AUTO:
        raise UsageError("--consumption: --attempts auto chooses per profile and length, and the spending table is "
                         "one for every profile; give a number of attempts", "qsdc link")
    distances = args.distances or list(CONSUMPTION_KM)
    report = consumption_report(profiles, distances, dt=args.dt, check_fraction=args.check_fraction,
                                shots=args.shots or 1000, attempts=args.attempts, epsilon=epsilon)
    print(report.table())
    if args.json:
        Path(args.json).write_text(report.to_json() + "\n")
        print(f"wrote {args.json}")
    return 0


def _reach_scenario(args, controller: str):
    """The scenario of ``--reach``; UsageError when it is no microgrid or does not run ``controller``."""
    scenario = load_scenario(args.reach)
    if scenario.model not in FINAL_DEVIATION:
        raise UsageError(f"--reach: {args.reach} is a {scenario.kind} scenario; the study checks a microgrid's "
                         f"criteria: give an AC or DC scenario, e.g. ac-step-load", "qsdc link")
    if controller not in scenario.controllers:
        raise UsageError(f"--controller: {args.reach} runs {', '.join(scenario.controllers)}, not {controller!r}",
                         "qsdc link")
    return scenario


def _secure_reach(args, profiles, epsilon) -> int:
    """``--reach SCENARIO --secure``: the secure reach per profile (:mod:`qsdc_ros.engine.secure_reach`)."""
    controller = args.controller or "qsdc-keyed"
    scenario = _reach_scenario(args, controller)
    if not controller_kind(controller).keyed:
        raise UsageError(f"--secure: {controller} keys no link; the secure reach runs a keyed controller "
                         "(qsdc-keyed) with key_mode=otp", "qsdc link")
    if args.attempts_list or args.attempts != 1:
        raise UsageError("--secure: the runs take copy_attempts=auto (--miss-target sets its target); drop "
                         "--attempts and --attempts-list", "qsdc link")
    if "eps_sec" in epsilon:
        raise UsageError("--secure chooses eps_sec per length from 1e-9 down to 1e-15 (the largest that meets "
                         "--epsilon-per-hour); give eps_cor only", "qsdc link")
    if scenario.link_lengths:
        raise UsageError(f"--secure: {args.reach} gives its links their own lengths (its fiber_km table); the "
                         "secure reach puts one length on every link", "qsdc link")
    overrides = {"shots": str(args.shots), "copy_miss_target": repr(args.miss_target),
                 **{k: repr(v) for k, v in epsilon.items()}}
    progress = None if args.quiet else (lambda what: print(f"link --reach {args.reach} --secure: {what}",
                                                           flush=True))
    study = secure_reach_study(args.reach, controller, profiles or ["ghz-ingaas", "snspd-ull"],
                               args.epsilon_per_hour, args.supply, overrides, args.max_km, progress=progress)
    return _report(args, study)


def _report(args, study) -> int:
    """Print a reach study, write its files to ``--out`` (and ``--json``), say where; the exit status."""
    print(study.markdown())
    out = Path(args.out)
    paths = [*study.write(out), study.plot(out)]
    print("wrote " + "  ".join(str(p) for p in paths))
    if args.json:
        Path(args.json).write_text(json.dumps(study.as_dict(), indent=2) + "\n")
        print(f"wrote {args.json}")
    return 0


def _reach(args, profiles) -> int:
    args.controller = args.controller or "qsdc"
    _reach_scenario(args, args.controller)

    distances = args.distances or [0.0, 10.0, 25.0, 50.0, 100.0]
    shots = [args.shots]
    attempts = args.attempts_list or [args.attempts]
    overrides = {"copy_miss_target": repr(args.miss_target)} if AUTO in attempts else None
    study = reach_study(args.reach, args.controller, profiles or ["ghz-ingaas", "snspd-ull"], distances, shots,
                        attempts, {**(overrides or {}), **parse_assignments(args.set)} or None,
                        progress=None if args.quiet else Progress(f"link --reach {args.reach}"))
    return _report(args, study)


def _link_arguments(p) -> None:
    p.formatter_class = argparse.RawDescriptionHelpFormatter
    p.description = textwrap.fill(
        "Per hardware profile (data/params/link-profiles.yaml) and fiber length: transmittance, QBER, the asymptotic "
        "decoy-state BB84 key rate and the finite-key rate at the profile's block size (bit/s), the time to fill one "
        "block, and what one QSDC link needs: the heralded copies per step and the photons per second at the control "
        "step; per profile, the longest fiber with a key. --reach SCENARIO runs a microgrid scenario over every "
        "profile and length in process against the paper's criteria (final deviation, sharing spread, restore "
        "times). --consumption: the bits one link spends in key_mode=otp (bits/step, bit/s; without and with check "
        "pairs, with shots) against each profile's finite-key rate per length, and the longest fiber that sustains "
        "each.", 88)
    p.epilog = ("Examples:\n  qsdc link\n  qsdc link --profiles gys --distances 0,50,100,142 --json link.json\n"
                "  qsdc link --consumption --profiles snspd-ull,ghz-ingaas\n"
                "  qsdc link --attempts auto --profiles snspd-ull\n"
                "  qsdc link --list\n  qsdc link --reach ac-step-load --profiles snspd-ull --distances 0,10 "
                "--out runs/reach\n  qsdc link --reach ac-step-load --profiles snspd-ull --distances 100 "
                "--attempts auto\n  qsdc link --reach ac-step-load --profiles ghz-ingaas,snspd-ull --secure")
    p.add_argument("--list", action="store_true", help="list the profiles with their sources, and stop")
    p.add_argument("--profiles", metavar="NAMES", help="comma-separated profiles (default: all but ideal)")
    p.add_argument("--distances", type=numbers(low=0, high=MAX_FIBER_KM), metavar="KM",
                   help="comma-separated fiber lengths in km (default 1,5,10,25,50,100,150; with --reach "
                        "0,10,25,50,100)")
    p.add_argument("--dt", type=real(above=0), default=0.01, help="QSDC control step for the photon rates (s, "
                                                                  "default 0.01)")
    p.add_argument("--shots", type=whole(*RunSettings.setting("shots").whole_bounds), default=0,
                   help="QSDC shots per step (default 0: exact expectations; --consumption: the shots column, "
                        "default 1000)")
    p.add_argument("--attempts", type=_attempt_type, default=1,
                   help="preparations of each QSDC copy per step, the receiver keeping the first heralded one "
                        "(default 1); auto: per profile and length the fewest that miss a step's copy with "
                        "probability <= --miss-target (an attempts column)")
    p.add_argument("--miss-target", type=real(above=0, below=1), default=MISS_TARGET, metavar="P",
                   help=f"with auto attempts: the most a step's copy may miss (default {MISS_TARGET:g}; the setting "
                        f"copy_miss_target)")
    p.add_argument("--optimised", action="store_true",
                   help="optimise the finite-key protocol parameters at each length (slower)")
    p.add_argument("--consumption", action="store_true",
                   help="key_mode=otp: bits a link spends against what each profile makes, and the crossovers")
    p.add_argument("--check-fraction", type=real(above=0), default=0.1,
                   help="--consumption: the check fraction of the column with check pairs (default 0.1)")
    p.add_argument("--reach", metavar="SCENARIO", help="run this microgrid scenario over the links instead")
    p.add_argument("--controller", help="--reach: the controller (default qsdc; with --secure qsdc-keyed)")
    p.add_argument("--secure", action="store_true",
                   help="--reach: per profile the secure reach, by bisection: the longest fiber on every link at "
                        "which the run (key_mode=otp, copy_attempts=auto) meets the criteria, every link's net key "
                        "rate covers its spending, and epsilon per hour is at most --epsilon-per-hour "
                        "(docs/links.md, 'Secure reach')")
    p.add_argument("--epsilon-per-hour", type=real(above=0, below=1), default=EPSILON_PER_HOUR, metavar="EPS",
                   help=f"--secure: epsilon per hour of steady state over every link, at most (default "
                        f"{EPSILON_PER_HOUR:g}); eps_sec is chosen per length from 1e-9 down to 1e-15")
    p.add_argument("--supply", choices=SUPPLIES, default=SUPPLIES[0],
                   help="--secure: continuous (every link makes block after block, as a run's pools do; every "
                        "block's message tags count) or on-demand (a link makes only the blocks it spends)")
    p.add_argument("--max-km", type=real(above=0, high=MAX_FIBER_KM), default=MAX_KM, metavar="KM",
                   help=f"--secure: the longest fiber searched (km, default {MAX_KM:g})")
    p.add_argument("--attempts-list", type=_attempts_list, metavar="COUNTS",
                   help="--reach: several attempt counts, e.g. 1,1000,auto")
    p.add_argument("--out", default="runs/reach", metavar="DIR", help="--reach: output folder (default runs/reach)")
    p.add_argument("--set", action="append", metavar="KEY=VALUE",
                   help="eps_sec or eps_cor of every profile's finite-key bound (default 1e-9 and 1e-15; --reach: "
                        "of its runs); repeatable")
    p.add_argument("--json", metavar="FILE", help="also write the figures as JSON")
    p.add_argument("--plot", metavar="PNG", help="also plot the key rates against length")
    p.add_argument("--quiet", action="store_true", help="--reach: no progress lines")
    p.set_defaults(func=cmd_link)


ARGUMENTS = {"link": _link_arguments}
