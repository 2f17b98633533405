"""One topic catalogue (qsdc_ros/plan/topics.py): the plans' topics, the nodes' types and QoS and the documentation's
topic table all come from it."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from qsdc_ros.plan import build_plan, topics

ROOT = Path(__file__).resolve().parents[2]
#: the pages that name topics
PAGES = [ROOT / "README.md", ROOT / "bags" / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
#: a topic name in backticks: `/qsdc/...`, `/clock`, `/diagnostics` (with <i>, <j> or DER ids)
NAMED = re.compile(r"`(/(?:qsdc/[\w<>/]+|clock|diagnostics))`")


def test_the_docs_topic_table_is_the_catalogue_s():
    text = (ROOT / "docs" / "ros.md").read_text()
    assert topics.markdown_table() in text, ("docs/ros.md's topic table is not the catalogue's; put this one in its "
                                             "place:\n" + topics.markdown_table())


def _entry_of(name: str):
    """The catalogue entry whose pattern names ``name`` (``<i>``/``<j>`` or DER ids), or None."""
    for entry in topics.ENTRIES:
        pattern = re.escape(entry.pattern).replace(r"\{i\}", r"(\d+|<i>)").replace(r"\{j\}", r"(\d+|<j>)")
        if re.fullmatch(pattern, name):
            return entry
    return None


@pytest.mark.parametrize("page", PAGES, ids=lambda p: p.relative_to(ROOT).as_posix())
def test_every_topic_the_pages_name_is_in_the_catalogue(page):
    unknown = sorted(name for name in set(NAMED.findall(page.read_text())) if _entry_of(name) is None)
    assert not unknown, f"not topics of the catalogue: {unknown}"


PLANS = [
    ("three-node", None, {}, {}),
    ("three-node", None, {}, {"attack": "forge:1>2:0.3", "links": "1>3"}),
    ("three-node", None, {}, {"intercept_resend": True}),
    ("three-node", "qsdc-keyed", {"link_keys": "bb84"}, {"intercept_resend": True}),
    ("three-node", "qsdc-keyed", {"link_keys": "bb84"}, {"recorder": False, "ders_per_process": 3}),
    ("ac-step-load", "dapi", {}, {"eavesdropper": False}),
    ("ac-step-load", "none", {}, {}),
]


@pytest.mark.parametrize("scenario,controller,settings,options", PLANS)
def test_a_plan_s_topics_are_the_catalogue_s(scenario, controller, settings, options):
    plan = build_plan(scenario, controller, settings, **options)
    for topic in plan.topics.values():
        entry = _entry_of(topic.name)
        assert entry is not None, topic.name
        assert (topic.kind, topic.type, topic.qos) == (entry.kind, entry.type, entry.qos), topic.name
        assert (topic.der is not None, topic.link is not None) == (entry.scope == "der", entry.scope == "link")
        assert topic.writers and set(topic.writers + topic.readers) <= set(plan.nodes), topic.name
    kinds = {t.kind for t in plan.topics.values()}
    assert {"measurement", "command", "clock", "state", "ready", "run_end", "diagnostics"} <= kinds
    assert ("link" in kinds) == (controller != "none")
    assert ("bb84_qubits" in kinds) == (settings.get("link_keys") == "bb84")


def test_every_word_of_the_rules_and_every_condition_is_known():
    for entry in topics.ENTRIES:
        assert set(entry.writers + entry.readers) <= set(topics.MEMBERS), entry.key
        assert entry.when in topics.CONDITIONS and entry.qos in topics.QOS_NAMES, entry.key
    for block in topics.BLOCKS:  # a block is laid out instance by instance: one scope
        assert len({entry.scope for entry in block}) == 1
    assert len(topics.CATALOGUE) == len(topics.ENTRIES)


@pytest.mark.ros
def test_the_catalogue_s_qos_names_and_types_resolve_in_ros():
    from qsdc_ros.ros.transport.message_types import message_class
    from qsdc_ros.ros.transport.qos import PROFILES

    assert set(PROFILES) == set(topics.QOS_NAMES)
    for type_name in topics.MESSAGE_TYPES:
        assert message_class(type_name).__name__ == type_name.rsplit("/", 1)[1]
