"""One version of the release, stated alike wherever a tool reads it: the package, its metadata for pip and for
colcon, the interface package, ``qsdc --version`` and a CHANGELOG.md section."""

from __future__ import annotations

import re
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import qsdc_ros

ROOT = Path(__file__).resolve().parent.parent


def test_every_place_states_the_package_version():
    version = qsdc_ros.__version__
    assert re.fullmatch(r"\d+\.\d+\.\d+", version)
    # (tomllib is Python 3.11+; the package runs on 3.10)
    assert re.search(r'^version = "([^"]+)"', (ROOT / "pyproject.toml").read_text(), re.M)[1] == version
    for xml in (ROOT / "package.xml", *sorted((ROOT / "msg_defs").glob("*/package.xml"))):
        assert ET.parse(xml).getroot().findtext("version") == version, xml


def test_qsdc_version_prints_it_and_the_changelog_has_its_section():
    out = subprocess.run([sys.executable, "-m", "qsdc_ros.cli", "--version"], capture_output=True, text=True,
                         check=True, cwd=ROOT).stdout
    assert out.strip() == f"qsdc {qsdc_ros.__version__}"
    changelog = (ROOT / "CHANGELOG.md").read_text()
    assert re.search(rf"^## \[{re.escape(qsdc_ros.__version__)}\] - \d{{4}}-\d\d-\d\d$", changelog, re.M)
