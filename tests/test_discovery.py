"""The discovery environment and Fast DDS profiles every process of a run gets (no ROS needed)."""

import xml.etree.ElementTree as ET

import pytest

from qsdc_ros.plan.build import build_plan
from qsdc_ros.ros.transport.discovery import HOSTS_PROFILE, LOCALHOST_PROFILE, PROFILE_VARIABLES, \
    discovery_environment

NS = {"f": "http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles"}


def transports(profile) -> dict[str, ET.Element]:
    """transport id -> descriptor, of the transports the profile's default participant uses."""
    root = ET.parse(profile).getroot()
    descriptors = {d.findtext("f:transport_id", namespaces=NS): d for d in root.iterfind(".//f:transport_descriptor",
                                                                                           NS)}
    participant = root.find(".//f:participant[@is_default_profile='true']", NS)
    assert participant.findtext(".//f:useBuiltinTransports", namespaces=NS) == "false"
    return {t.text: descriptors[t.text] for t in participant.iterfind(".//f:userTransports/f:transport_id", NS)}


@pytest.fixture
def no_profile(monkeypatch):
    for variable in PROFILE_VARIABLES:
        monkeypatch.delenv(variable, raising=False)
    return monkeypatch


def test_a_run_on_one_host_gets_the_loopback_profile_and_not_ros_localhost_range(no_profile):
    """ROS's LOCALHOST range always adds Fast DDS's shared memory, which loses a SIGKILLed process started again:
    a plan on one host gets SYSTEM_DEFAULT and the loopback profile instead."""
    env = discovery_environment(build_plan("three-node"))
    assert env["ROS_AUTOMATIC_DISCOVERY_RANGE"] == "SYSTEM_DEFAULT"
    assert {env[v] for v in PROFILE_VARIABLES} == {str(LOCALHOST_PROFILE)}
    (udp,) = transports(LOCALHOST_PROFILE).values()
    assert udp.findtext("f:type", namespaces=NS) == "UDPv4"
    assert [a.text for a in udp.iterfind(".//f:interfaceWhiteList/f:address", NS)] == ["127.0.0.1"]
    root = ET.parse(LOCALHOST_PROFILE).getroot()
    peers = [a.text for a in root.iterfind(".//f:initialPeersList//f:address", NS)]
    unicast = [a.text for a in root.iterfind(".//f:metatrafficUnicastLocatorList//f:address", NS)]
    assert peers == unicast == ["127.0.0.1"]  # a unicast locator of its own: Fast DDS adds no multicast one


def test_a_node_process_started_by_a_run_process_gets_the_same_environment(no_profile):
    """The launcher's children inherit the profile variable: it is ours, not the user's, and changes nothing."""
    plan = build_plan("three-node")
    first = discovery_environment(plan)
    for variable, value in first.items():
        no_profile.setenv(variable, value)
    assert discovery_environment(plan) == first


def test_a_profile_of_the_users_own_is_kept(no_profile, tmp_path):
    mine = tmp_path / "mine.xml"
    no_profile.setenv("FASTRTPS_DEFAULT_PROFILES_FILE", str(mine))
    assert discovery_environment(build_plan("three-node")) == {"ROS_AUTOMATIC_DISCOVERY_RANGE": "LOCALHOST"}
    env = discovery_environment(build_plan("three-node", hosts=["A=plant,der1", "B=der2,der3"]))
    assert not set(PROFILE_VARIABLES) & set(env)


def test_runs_over_hosts_use_udp_only_too(no_profile):
    env = discovery_environment(build_plan("three-node", hosts=["A=plant,der1", "B=der2,der3"]))
    assert {env[v] for v in PROFILE_VARIABLES} == {str(HOSTS_PROFILE)}
    assert [t.findtext("f:type", namespaces=NS) for t in transports(HOSTS_PROFILE).values()] == ["UDPv4"]
