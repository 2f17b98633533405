"""Message types by name (``pkg/msg/Type``): their Python classes, their ``.msg`` definitions and type hashes.

The definitions are the ros2msg schema text rosbag2 (Jazzy) stores in MCAP
(``.msg`` text followed, for each dependency, by a line of 80 ``=``, ``MSG:
pkg/Type`` and its text) and Foxglove reads; the hashes are the RIHS01 type
hashes of the installed type descriptions. The classes are imported on use, so
this module imports without ROS.
"""

from __future__ import annotations

import importlib
import json
import os
import re
import sys
from pathlib import Path

_SEPARATOR = "=" * 80
_PRIMITIVE = re.compile(r"^(bool|byte|char|u?int(8|16|32|64)|float(32|64)|string|wstring|octet|double|float|"
                        r"long|short|unsigned .*|boolean)$")


def _split(type_name: str) -> tuple[str, str]:
    """``pkg/msg/Type`` or ``pkg/Type`` -> (pkg, Type)."""
    parts = type_name.split("/")
    return parts[0], parts[-1]


def _share_dir(package: str) -> Path:
    """``share/<package>`` of the venv the wheels and qsdc_msgs are installed in (or of AMENT_PREFIX_PATH)."""
    prefixes = [sys.prefix] + [p for p in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep) if p]
    for prefix in prefixes:
        candidate = Path(prefix) / "share" / package
        if candidate.is_dir():
            return candidate
    raise FileNotFoundError(f"no share/{package} under {prefixes}; is the message package installed?")


def message_class(type_name: str):
    """The Python class of ``pkg/msg/Type``."""
    package, name = _split(type_name)
    return getattr(importlib.import_module(f"{package}.msg"), name)


def _dependencies(type_name: str) -> list[str]:
    """Every message type ``type_name`` uses, depth first, each once (``pkg/Type`` form)."""
    seen: list[str] = []

    def visit(name: str) -> None:
        for field_type in message_class(name).get_fields_and_field_types().values():
            inner = re.sub(r"^sequence<(.*?)(, \d+)?>$", r"\1", field_type)
            inner = re.sub(r"\[\d*\]$", "", inner)
            if "/" in inner and not _PRIMITIVE.match(inner):
                pkg, typ = _split(inner)
                dep = f"{pkg}/{typ}"
                if dep not in seen:
                    seen.append(dep)
                    visit(dep)

    visit(type_name)
    return seen


def message_definition(type_name: str) -> str:
    """The ros2msg schema text of ``pkg/msg/Type`` with all its dependencies."""
    package, name = _split(type_name)
    text = (_share_dir(package) / "msg" / f"{name}.msg").read_text()
    for dep in _dependencies(type_name):
        pkg, typ = _split(dep)
        dep_text = (_share_dir(pkg) / "msg" / f"{typ}.msg").read_text()
        text += f"\n{_SEPARATOR}\nMSG: {pkg}/{typ}\n{dep_text}"
    return text


def type_hash(type_name: str) -> str:
    """The RIHS01 type hash of ``pkg/msg/Type`` (from the installed type description)."""
    package, name = _split(type_name)
    path = _share_dir(package) / "msg" / f"{name}.json"
    data = json.loads(path.read_text())
    full = f"{package}/msg/{name}"
    return next(h["hash_string"] for h in data["type_hashes"] if h["type_name"] == full)
