"""The ROS shell's layout, read from its source: its subpackages import only downward, none of its modules is in an
import circle, and what must run without ROS imports without it."""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import pytest

from timing import deadline

ROS = Path(__file__).resolve().parents[2] / "qsdc_ros" / "ros"
#: the subpackages from the bottom up; one may import from its own and from those of a lower rank
RANK = {"transport": 0, "recording": 1, "live": 2, "nodes": 3, "launch": 4, "tools": 4}
#: modules that import where rclpy and the ROS message packages are missing
WITHOUT_ROS = ["transport.wire", "transport.message_types", "transport.discovery", "recording.mcap_reader",
               "recording.bag_dir", "live.live_view", "live.foxglove_layout", "nodes.command", "nodes.stdout_lines",
               "nodes.diagnostics", "launch.launcher", "launch.isolation", "tools.collect"]


def _module(path: Path) -> str:
    return ".".join(path.relative_to(ROS).with_suffix("").parts).removesuffix(".__init__")


def _imports(path: Path) -> set[str]:
    """The modules of qsdc_ros.ros (relative to it) that ``path`` imports, at its top or inside functions."""
    package = _module(path).split(".")[:-1] if path.name != "__init__.py" else _module(path).split(".")
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom) and node.level:
            base = package[:len(package) - (node.level - 1)] if node.level > 1 else package
            if node.level - 1 > len(package):
                continue  # above qsdc_ros.ros: the core
            target = base + (node.module.split(".") if node.module else [])
            names = [[*target, alias.name] for alias in node.names]
            for name in names:  # ``from . import codec`` imports a module, ``from .codec import x`` the module
                dotted = ".".join(name)
                found.add(dotted if (ROS / Path(*name)).with_suffix(".py").is_file() else ".".join(target))
    return {m for m in found if m and (ROS / Path(*m.split("."))).with_suffix(".py").is_file()}


MODULES = {_module(p): _imports(p) for p in sorted(ROS.rglob("*.py"))}


def test_the_subpackages_import_only_downward():
    wrong = [f"{m} imports {t}" for m, targets in MODULES.items() if "." in m for t in targets
             if t.split(".")[0] != m.split(".")[0] and RANK[t.split(".")[0]] >= RANK[m.split(".")[0]]]
    assert not wrong, wrong


def test_no_module_of_the_ros_shell_is_in_an_import_circle():
    def circle_from(start: str, path: list[str]) -> list[str] | None:
        for target in sorted(MODULES.get(path[-1], ())):
            if target == start:
                return [*path, start]
            if target not in path:
                found = circle_from(start, [*path, target])
                if found:
                    return found
        return None

    circles = [c for m in MODULES if (c := circle_from(m, [m]))]
    assert not circles, " -> ".join(circles[0])


@pytest.mark.parametrize("module", WITHOUT_ROS)
def test_what_runs_without_ros_imports_without_it(module):
    hide = "import sys\nfor name in ('rclpy', 'qsdc_msgs', 'std_msgs', 'diagnostic_msgs', 'rosgraph_msgs'):\n" \
           "    sys.modules[name] = None\n"
    proc = subprocess.run([sys.executable, "-c", hide + f"import qsdc_ros.ros.{module}"], capture_output=True,
                          text=True, timeout=deadline(120))
    assert proc.returncode == 0, proc.stderr
