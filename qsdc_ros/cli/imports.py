"""``qsdc import pandapower NETWORK``: a pandapower network as an islanded AC scenario in the project's own files."""

from __future__ import annotations

import argparse
import logging
import warnings
from pathlib import Path

from ..scenario import pandapower_import as importer
from ..schema.params import PARAMS_DIR
from .errors import UsageError

#: where the shipped scenarios live (``--ship`` writes there)
SCENARIOS_DIR = PARAMS_DIR.parent / "scenarios"


def cmd_import(args) -> int:
    """Island the network, write its scenario and parameter files, and print what was removed, dropped and
    scaled."""
    prog = "qsdc import"
    logging.getLogger("pandapower").setLevel(logging.ERROR)  # its "numba cannot be imported" notice
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # pandas' and pandapower's deprecation notices while building nets
            if args.ship:
                if args.network not in importer.NETWORKS:
                    raise UsageError(f"--ship writes the built-in networks only ({', '.join(importer.NETWORKS)})",
                                     prog)
                grid = importer.island(importer.load_network(args.network), args.network,
                                       importer.NETWORKS[args.network][2])
                scenario, params = SCENARIOS_DIR / f"{args.network}.yaml", PARAMS_DIR / f"{args.network}.yaml"
                importer.write(grid, scenario, params, args.network)
            else:
                grid, scenario, params = importer.import_network(args.network, Path(args.out))
    except importer.ImportRefused as exc:
        raise UsageError(exc, prog) from None
    for line in importer.report(grid):
        print(line)
    print(f"wrote {scenario}  {params}")
    return 0


def _import_arguments(p) -> None:
    p.formatter_class = argparse.RawDescriptionHelpFormatter
    p.description = (
        "Read a pandapower network (cigre-mv, mv-oberrhein, or a pandapower JSON file), island it at its\n"
        "substation (transformers, external grids and the HV side removed; every switch closed) and write an AC\n"
        "scenario and its parameter file (every value with unit and source; running them needs no pandapower):\n"
        "each sgen, gen and storage a droop DER with its gain from its rating, lines from their per-km values,\n"
        "constant-impedance loads scaled to half the DERs' capacity, communication links to the electrically\n"
        "nearest DERs with fiber_km from the line lengths. docs/benchmark-grids.md gives the rules.")
    p.epilog = ("Examples:\n  qsdc import pandapower cigre-mv --out runs/grids\n"
                "  qsdc run runs/grids/cigre-mv.yaml\n  qsdc import pandapower my-net.json --out runs/grids")
    p.add_argument("source", choices=["pandapower"], help="the tool the network comes from")
    p.add_argument("network", metavar="NETWORK", help=f"{', '.join(importer.NETWORKS)}, or a pandapower JSON file")
    p.add_argument("--out", default="runs/import", metavar="DIR",
                   help="folder for NAME.yaml and NAME.params.yaml (default runs/import)")
    p.add_argument("--ship", action="store_true",
                   help="write a built-in network into the package's data/scenarios/ and data/params/ (maintainers)")
    p.set_defaults(func=cmd_import)


ARGUMENTS = {"import": _import_arguments}
