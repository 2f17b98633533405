"""The discovery environment and Fast DDS profiles every process of a run gets (no ROS needed)."""

import xml.etree.ElementTree as ET

import pytest

from qsdc_ros.plan.build import build_plan
from qsdc_ros.ros.transport.discovery import HOSTS_PROFILE, LOCALHOST_PROFILE, PROFILE_VARIABLES, discovery_environment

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


@pytest.mark.parametrize("hosts", [None, ["A=plant,der1", "B=der2,der3"]])
def test_our_profiles_free_history_memory_and_rmw_takes_it_from_them(no_profile, hosts):
    """Every writer and reader of a run frees a sample's memory when it leaves the history (DYNAMIC), and
    rmw_fastrtps is told to take that from the profile (it sets PREALLOCATED_WITH_REALLOC otherwise); what rmw
    would set besides is set as it would: synchronous publishing, no data sharing, discovery's histories
    reallocating. A profile of the user's own gets neither."""
    env = discovery_environment(build_plan("three-node", hosts=hosts))
    assert env["RMW_FASTRTPS_USE_QOS_FROM_XML"] == "1"
    root = ET.parse(env["FASTRTPS_DEFAULT_PROFILES_FILE"]).getroot()
    writer = root.find("f:profiles/f:data_writer[@is_default_profile='true']", NS)
    reader = root.find("f:profiles/f:data_reader[@is_default_profile='true']", NS)
    for endpoint in (writer, reader):
        assert endpoint.findtext("f:historyMemoryPolicy", namespaces=NS) == "DYNAMIC"
        assert endpoint.findtext("f:qos/f:data_sharing/f:kind", namespaces=NS) == "OFF"
    assert writer.findtext("f:qos/f:publishMode/f:kind", namespaces=NS) == "SYNCHRONOUS"
    builtin = root.find(".//f:participant[@is_default_profile='true']/f:rtps/f:builtin", NS)
    assert builtin.findtext("f:readerHistoryMemoryPolicy", namespaces=NS) == "PREALLOCATED_WITH_REALLOC"
    assert builtin.findtext("f:writerHistoryMemoryPolicy", namespaces=NS) == "PREALLOCATED_WITH_REALLOC"
    no_profile.setenv("FASTRTPS_DEFAULT_PROFILES_FILE", "/somewhere/mine.xml")
    assert "RMW_FASTRTPS_USE_QOS_FROM_XML" not in discovery_environment(build_plan("three-node", hosts=hosts))
