"""Every ``qsdc`` line of the README and of ``docs/*.md``, and every command the demo prints, is one the command
line takes; and the documentation keeps to what is current (its history is CHANGELOG.md).

A line without placeholders must parse as it is written (and a sample it names
must exist); a synopsis (``SCENARIO``, ``[--seed N]``, ``a|b``) must name a
command that exists and only options that command has.
"""

from __future__ import annotations

import argparse
import re
import shlex
from pathlib import Path

import pytest

from qsdc_ros.cli import UsageError, build_parser

ROOT = Path(__file__).resolve().parents[2]
#: the documents whose commands are checked: the README and every page of docs/
DOCUMENTS = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
PLACEHOLDER = re.compile(r"\[|\||\.\.\.|<|…|\b[A-Z][A-Z_]*\b")


def readme_commands(path: Path = ROOT / "README.md") -> list[str]:
    """``qsdc ...`` / ``./qsdc ...`` lines of a Markdown file's code blocks (continuation lines joined, comments
    cut) and its inline code spans."""
    text = path.read_text()
    found = []
    for block in re.findall(r"```[a-z]*\n(.*?)```", text, re.S):
        open_command = continued = False  # the line before was a command / ended in a backslash
        for raw in block.splitlines():
            line = re.sub(r"\s+#\s.*$|\s{3,}\(.*\)$", "", raw.strip())  # a comment, the demo's "(what it does)"
            joins = open_command and (continued or re.match(r"\s+\[", raw))
            continued = line.endswith("\\")
            line = line.removesuffix("\\").rstrip()
            if joins:
                found[-1] += " " + line
            elif line.startswith(("qsdc ", "./qsdc ")) and not re.match(r"qsdc\s{2,}", line):  # not the layout list
                found.append(line)
                open_command = True
            else:
                open_command = continued = False
    found += re.findall(r"`((?:\./)?qsdc (?:[^`]+))`", text)
    return found


def subparsers(parser: argparse.ArgumentParser) -> dict[str, argparse.ArgumentParser]:
    (action,) = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
    return action.choices


def check(command: str) -> None:
    parser = build_parser()
    words = command.split()[1:]
    if words == ["..."]:  # "qsdc ...": the command line as a whole
        return
    if len(words) == 1:  # "qsdc plot": a command named in the text
        assert words[0] in subparsers(parser), f"{command!r}: no command {words[0]!r}"
        return
    if PLACEHOLDER.search(command):  # a synopsis: the command and its options must exist
        sub = subparsers(parser).get(words[0])
        assert sub is not None, f"{command!r}: no command {words[0]!r}"
        for option in re.findall(r"(?<![\w-])--[a-z][a-z-]*", command):
            assert option in sub._option_string_actions, f"{command!r}: qsdc {words[0]} has no {option}"
        return
    argv = shlex.split(command)[1:]
    try:
        parser.parse_args(argv)
    except SystemExit as exc:
        if exc.code not in (0, None):  # --help exits 0
            pytest.fail(f"{command!r} does not parse (exit {exc.code})")
    except UsageError as exc:
        pytest.fail(f"{command!r} does not parse ({exc})")
    for arg in argv:
        if arg.startswith("bags/"):
            assert (ROOT / arg).exists(), f"{command!r}: {arg} does not exist"


COMMANDS = [(path.relative_to(ROOT).as_posix(), command) for path in DOCUMENTS for command in readme_commands(path)]


def test_the_readme_has_its_commands():
    assert len(COMMANDS) > 40
    readme = [c for doc, c in COMMANDS if doc == "README.md"]
    assert len(readme) > 10 and any(c.startswith("./qsdc ") for c in readme)
    text = (ROOT / "README.md").read_text()
    assert "./scripts/demo" in text and "./scripts/test" in text
    assert len(text.splitlines()) <= 200


def test_every_docs_page_is_linked_from_the_readme():
    text = (ROOT / "README.md").read_text()
    for path in DOCUMENTS[1:]:
        assert f"(docs/{path.name})" in text, f"README.md does not link docs/{path.name}"


@pytest.mark.parametrize(("doc", "command"), COMMANDS, ids=[f"{d}: {c}" for d, c in COMMANDS])
def test_readme_command(doc, command):
    check(command)


#: development history, which belongs in CHANGELOG.md (dated benchmark figures are fine)
HISTORY = re.compile(r"\bissues? \d+|\bissue-\d+|\bbase commit|\bcommit [0-9a-f]{7}\b|\b(?:an |the )?earlier "
                     r"(?:session|sitting|run)|\bmeasured earlier|\bruns? ago\b|\bprevious version\b", re.I)


@pytest.mark.parametrize("path", DOCUMENTS, ids=lambda p: p.relative_to(ROOT).as_posix())
def test_no_development_history_outside_the_changelog(path):
    found = [m.group(0) for m in HISTORY.finditer(path.read_text())]
    assert not found, f"{path.name}: history belongs in CHANGELOG.md: {found}"


def test_the_commands_the_demo_prints():
    from qsdc_ros.demo import next_commands

    commands = next_commands(Path("runs/demo/ac-step-load-qsdc-ros"))
    assert [c.split()[1] for c, _why in commands] == ["plot", "health", "attack"]
    for command, _why in commands:
        assert command.startswith("./qsdc ")
        check(command)
