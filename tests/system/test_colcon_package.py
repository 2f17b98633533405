"""The ROS package: manifests colcon and catkin_pkg accept, one entry point per node, and a real colcon build.

The build test is ``scripts/colcon-check --quick``: a fresh colcon workspace of
this repository built against the pip-installed ROS 2 of .venv, sourced, and
its installed entry points run (``--help`` of each, a three-node run of one
process per node). The full check (qsdc_msgs built by colcon too, and the
launcher) is ``scripts/colcon-check``, whose result docs/benchmarks.md quotes.
"""

from __future__ import annotations

import shutil
import signal
import subprocess
import sys
from pathlib import Path

import pytest

from helpers import stop_process
from timing import deadline

ROOT = Path(__file__).resolve().parents[2]


def test_both_manifests_are_valid_ros_packages():
    from catkin_pkg.package import parse_package  # scripts/setup installs it (the msgbuild extra)

    python = parse_package(ROOT / "package.xml")
    msgs = parse_package(ROOT / "msg_defs" / "qsdc_msgs" / "package.xml")
    assert (python.name, python.package_format, python.get_build_type()) == ("qsdc_ros", 3, "ament_python")
    assert (msgs.name, msgs.get_build_type()) == ("qsdc_msgs", "ament_cmake")
    assert {"rclpy", "qsdc_msgs", "diagnostic_msgs"} <= {d.name for d in python.exec_depends}
    assert (ROOT / "resource" / "qsdc_ros").is_file()  # the ament index marker setup.py installs


def test_every_node_role_has_its_console_entry_point():
    from importlib.metadata import distribution

    from qsdc_ros.plan.model import ROLES

    # pyproject.toml's [project.scripts] as installed (scripts/setup installs again whenever pyproject.toml changes)
    scripts = {e.name: e.value for e in distribution("qsdc_ros").entry_points if e.group == "console_scripts"}
    for role in (*ROLES, "process"):  # each node module's own main()
        module = "process" if role == "process" else f"{role}_node"
        assert scripts[f"qsdc_{role}"] == f"qsdc_ros.ros.nodes.{module}:main", role
    for name in scripts:
        assert shutil.which(name, path=str(Path(sys.executable).parent)), f"{name} not installed in the venv"


@pytest.mark.ros
@pytest.mark.slow
def test_a_fresh_colcon_workspace_builds_and_its_entry_points_run(tmp_path, ros_domain):
    assert shutil.which("colcon", path=str(Path(sys.executable).parent)), \
        "colcon is not installed in this venv (scripts/setup installs it: the dev extra)"
    domain_id, env = ros_domain
    # in a session of its own, so that the nodes the script starts go with it if the test stops it
    check = subprocess.Popen([str(ROOT / "scripts" / "colcon-check"), "--quick", str(tmp_path / "ws")], env=env,
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True)
    try:
        out, err = check.communicate(timeout=deadline(600))
    finally:
        stop_process(check, signal.SIGTERM, group=True)
    assert check.returncode == 0, out + err
    assert "colcon-check: colcon build: qsdc_ros in" in out
    assert f"imports {tmp_path / 'ws' / 'install' / 'qsdc_ros'}" in out
    assert "7 entry points in install/qsdc_ros/lib/qsdc_ros answer --help" in out
    assert f"qsdc_der x3 + qsdc_plant (ROS domain {domain_id}): three-node, 100 steps" in out
    summary = (tmp_path / "ws" / "nodes" / "summary.json").read_text()
    assert '"scenario": "three-node"' in summary
