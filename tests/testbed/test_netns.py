"""The network-namespace harness of testbed/netns.py: reachability, multicast, delay, loss, partitions, cleanup,
and two rclpy processes on two "hosts"."""

from __future__ import annotations

import errno
import json
import math
import os
import select
import signal
import socket
import statistics
import struct
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

from testbed import netns
from testbed.netns import LinkShape, NetnsError, TestNetwork, reap_stale, ros_env

from timing import deadline

pytestmark = pytest.mark.netns

DELAY_MS = 5.0
LOSS = 0.1
GROUP = "239.255.0.1"  # Fast DDS's default discovery group


@pytest.fixture(scope="module")
def net():
    """A plain pair A, B; C with 5 ms each way; D with 10 % loss each way (shared by the read-only tests)."""
    with TestNetwork(["A", "B", "C", "D"],
                     links={"C": LinkShape(delay_ms=DELAY_MS, seed=3), "D": LinkShape(loss=LOSS, seed=4)}) as n:
        yield n


def bound(net: TestNetwork, host: str, port: int, rcvbuf: int = 0) -> socket.socket:
    sock = net.socket(host)
    if rcvbuf:
        sock.setsockopt(socket.SOL_SOCKET, netns.SO_RCVBUFFORCE, rcvbuf)
    sock.bind((net.address(host), port))
    return sock


def echo(client: socket.socket, server: socket.socket, to, payload: bytes, timeout_s: float) -> float | None:
    """One UDP echo (the server side answered in this thread): its round-trip time (s), None if lost."""
    start = time.monotonic()
    client.sendto(payload, to)
    if not select.select([server], [], [], timeout_s)[0]:
        return None
    data, peer = server.recvfrom(2048)
    server.sendto(data, peer)
    while True:  # an echo of an earlier probe may come late (a loaded host): it is not this one's
        if not select.select([client], [], [], max(0.0, start + 2 * timeout_s - time.monotonic()))[0]:
            return None
        if client.recv(2048) == payload:
            return time.monotonic() - start


def first_answer(client, server, to, deadline_s: float, period_s: float = 0.05) -> float | None:
    """Probe every ``period_s`` until an echo comes back; the time (s) that took, None after ``deadline_s`` on the
    reference host (:func:`timing.deadline` of it here)."""
    deadline_s = deadline(deadline_s)
    start = time.monotonic()
    for k in range(int(deadline_s / period_s) + 1):
        if time.monotonic() - start > deadline_s:
            break
        if echo(client, server, to, b"probe%d" % k, period_s) is not None:
            return time.monotonic() - start
        drain(client), drain(server)
    return None


def drain(sock: socket.socket, limit: int = 100_000) -> int:
    count = 0
    for _ in range(limit):
        if not select.select([sock], [], [], 0)[0]:
            break
        sock.recv(65536)
        count += 1
    return count


def harness_namespaces(tag: str) -> list[str]:
    out = subprocess.run(["ip", "netns", "list"], capture_output=True, text=True, check=True).stdout
    return [line.split()[0] for line in out.splitlines() if f"-{tag}-" in line]


def root_links() -> set[str]:
    return {link["ifname"] for link in json.loads(
        subprocess.run(["ip", "-j", "link", "show"], capture_output=True, text=True, check=True).stdout)}


def exited(pidfd: int) -> bool:
    """True once the process of ``pidfd`` has ended (a pidfd polls readable then; no PID reuse race)."""
    return bool(select.select([pidfd], [], [], 0)[0])


# ----------------------------------------------------------------------------------------------------------------
def test_unicast_between_every_pair(net):
    socks = {h: bound(net, h, 40001) for h in net.hosts}
    for src in net.hosts:
        for dst in net.hosts:
            if src == dst:
                continue
            # D loses 10 % of its frames: a few tries (each bounded) make a false failure ~1e-10
            for _ in range(10):
                socks[src].sendto(f"{src}>{dst}".encode(), (net.address(dst), 40001))
                if select.select([socks[dst]], [], [], 0.5)[0]:
                    break
            else:
                pytest.fail(f"no datagram from {src} reached {dst} in 10 tries")
            data, (addr, port) = socks[dst].recvfrom(100)
            assert (data, addr, port) == (f"{src}>{dst}".encode(), net.address(src), 40001)
            drain(socks[dst])
    # no route leads out of the subnet (the address is in 198.18.0.0/15, so even a leak would be harmless)
    with pytest.raises(OSError) as err:
        socks["A"].sendto(b"x", ("198.19.255.254", 40001))
    assert err.value.errno == errno.ENETUNREACH
    assert [net.address(h) for h in net.hosts] == ["198.18.0.1", "198.18.0.2", "198.18.0.3", "198.18.0.4"]


def test_multicast_reaches_every_other_host(net):
    port = 40002
    receivers, senders = {}, {}
    for h in net.hosts:
        rx = net.socket(h)
        rx.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        rx.bind((GROUP, port))
        # the default interface: the harness's multicast route picks qsdc0, as it does for Fast DDS
        rx.setsockopt(socket.IPPROTO_IP, socket.IP_ADD_MEMBERSHIP, struct.pack("4s4s", socket.inet_aton(GROUP),
                                                                              socket.inet_aton("0.0.0.0")))
        receivers[h] = rx
        senders[h] = net.socket(h)
    seen = {h: set() for h in net.hosts}
    want = {h: set(net.hosts) - {h} for h in net.hosts}
    give_up = time.monotonic() + deadline(10.0)
    for _ in range(200):  # rounds of one datagram per sender; D's loss needs a few
        if seen == want or time.monotonic() > give_up:
            break
        for h, tx in senders.items():
            tx.sendto(h.encode(), (GROUP, port))
        end = time.monotonic() + 0.05
        while time.monotonic() < end:
            ready, _, _ = select.select(list(receivers.values()), [], [], max(0.0, end - time.monotonic()))
            for h, rx in receivers.items():
                if rx in ready:
                    data, (addr, _) = rx.recvfrom(100)
                    assert addr == net.address(data.decode())
                    seen[h].add(data.decode())
        for h in net.hosts:
            seen[h].discard(h)  # a host hears itself (IP_MULTICAST_LOOP); that is not what is tested
    assert seen == want


def test_shaped_link_adds_its_delay_each_way(net):
    shaped = netns.measure_rtt(net, "A", "C", count=200)
    plain = netns.measure_rtt(net, "A", "B", count=50)
    assert None not in shaped and None not in plain
    rtt, base = statistics.median(shaped) * 1e3, statistics.median(plain) * 1e3
    # Lower bounds only: the relay never releases a frame before its due time, so every round trip is >= 2 x
    # delay, and the shaped path is slower than the plain one by about that. How little it adds on top (median
    # 10.4-11.0 ms for 2 x 5 ms here) is a figure of `qsdc bench netns`, not a test: a loaded host adds its own.
    assert min(shaped) * 1e3 >= 2 * DELAY_MS
    assert rtt >= 2 * DELAY_MS, f"median RTT {rtt:.2f} ms for 2 x {DELAY_MS} ms"
    assert rtt - base >= 2 * DELAY_MS - 1.0, f"shaped {rtt:.2f} ms vs plain {base:.2f} ms"
    status = net.shape("C")
    assert status.shape == LinkShape(delay_ms=DELAY_MS, seed=3) and status.up
    assert status.to_switch.forwarded >= 200 and status.to_host.forwarded >= 200
    assert status.to_switch.dropped == status.to_host.dropped == 0


def test_loss_fraction_each_way_matches_the_probability(net):
    n = 2000
    a, d = bound(net, "A", 40004, rcvbuf=8 << 20), bound(net, "D", 40004, rcvbuf=8 << 20)
    assert first_answer(a, d, (net.address("D"), 40004), 10.0) is not None  # ARP resolved, queues empty
    drain(a), drain(d)
    # The number lost is Binomial(n, p): mean n p = 200, sd sqrt(n p (1 - p)) = 13.4 datagrams. A band of
    # +-5 sd (133-267) fails a correct relay with probability < 1e-6, and rejects the likely bugs: loss applied
    # twice (2p: 400 expected) or on one direction only (0 the other way) or halved (p/2: 100).
    sd = math.sqrt(n * LOSS * (1 - LOSS))
    for name, tx, rx, to, direction in (("D -> A", d, a, (net.address("A"), 40004), "to_switch"),
                                        ("A -> D", a, d, (net.address("D"), 40004), "to_host")):
        before = getattr(net.shape("D"), direction)
        for k in range(n):
            tx.sendto(b"%d" % k, to)
            if k % 50 == 49:
                time.sleep(0.005)  # paced (~10 k/s): no queue on the way may overflow
        give_up = time.monotonic() + deadline(10.0)
        after = getattr(net.shape("D"), direction)
        while (after.frames - before.frames < n or after.queued) and time.monotonic() < give_up:
            time.sleep(0.02)
            after = getattr(net.shape("D"), direction)
        forwarded = after.forwarded - before.forwarded
        got = 0
        while got < forwarded and select.select([rx], [], [], 1.0)[0]:  # each wait bounded; at most n rounds
            got += drain(rx)
        lost = n - got
        assert abs(lost - n * LOSS) <= 5 * sd, f"{name}: {lost} of {n} lost for p = {LOSS}"
        # every loss is the relay's draw and every forwarded frame arrived (an ARP frame may be among them)
        assert after.overflow == before.overflow and after.kernel_dropped == before.kernel_dropped
        assert 0 <= forwarded - got <= 3 and 0 <= (after.dropped - before.dropped) - lost <= 3, \
            (name, before, after, got)


def test_relay_forwards_a_paced_stream_without_losing_a_frame():
    # Nothing is lost for want of room: a relay without loss forwards every frame of a steady stream. How many
    # frames per second it can carry (~115 000-170 000/s here, 2-3 us of CPU per frame; DDS traffic of a 15-DER
    # run is a few 10 000/s) is a figure of `qsdc bench netns`: on a loaded host the sender itself falls behind.
    with TestNetwork(["A", "B"], links={"B": LinkShape(delay_ms=1.0)}) as net:
        result = netns.measure_relay(net, "A", "B", rate_hz=2_000, duration_s=1.0)
        assert result["sent"] > 0 and result["received"] == result["sent"] and result["lost"] == 0, result


def test_set_shape_changes_the_delay_while_running():
    with TestNetwork(["A", "B"], links={"B": LinkShape(delay_ms=1.0)}) as net:
        fast = statistics.median(netns.measure_rtt(net, "A", "B", count=30)) * 1e3
        net.set_shape("B", LinkShape(delay_ms=1.0, delay_to_host_ms=10.0))
        slow = statistics.median(netns.measure_rtt(net, "A", "B", count=30)) * 1e3
        assert fast >= 2.0 and slow >= 11.0, (fast, slow)  # lower bounds only: a loaded host adds its own delay
        assert net.shape("B").shape.direction(to_host=True) == (10.0, 0.0)
        with pytest.raises(NetnsError, match="plain veth"):
            net.set_shape("A", LinkShape(delay_ms=1.0))


def test_relays_can_run_real_time():
    with TestNetwork(["A", "B"], links={"B": LinkShape(delay_ms=1.0)}, relay_realtime=True) as net:
        assert os.sched_getscheduler(net._hosts["B"].relay.proc.pid) == os.SCHED_FIFO
        assert None not in netns.measure_rtt(net, "A", "B", count=5)


@pytest.mark.parametrize("cut", ["B", "C"], ids=["veth-host", "relay-host"])
def test_partition_drops_both_ways_and_heals(cut):
    with TestNetwork(["A", "B", "C"], links={"C": LinkShape(delay_ms=2.0)}) as net:
        other = "B" if cut == "C" else "C"
        port = 40006
        a, x, o = bound(net, "A", port), bound(net, cut, port), bound(net, other, port)
        to_x, to_a, to_o = (net.address(cut), port), (net.address("A"), port), (net.address(other), port)
        assert first_answer(a, x, to_x, 10.0) is not None
        assert first_answer(o, x, to_x, 10.0) is not None

        net.set_link(cut, up=False)
        assert not net.shape(cut).up
        for k in range(20):
            a.sendto(b"a%d" % k, to_x)
            o.sendto(b"o%d" % k, to_x)
            x.sendto(b"x%d" % k, to_a)
            x.sendto(b"x%d" % k, to_o)
        # absence needs a wait: 0.5 s is 250 x the 2 ms a delivered datagram would take
        assert select.select([a, x, o], [], [], 0.5)[0] == []
        assert first_answer(a, o, to_o, 5.0) is not None, "the hosts not cut off must still reach each other"

        net.set_link(cut, up=True)
        assert net.shape(cut).up
        healed = first_answer(a, x, to_x, 10.0)
        assert healed is not None, f"{cut} unreachable 10 s after set_link(up=True)"
        assert first_answer(x, o, to_o, 10.0) is not None


def test_kill_host_kills_its_processes_and_nothing_else():
    with TestNetwork(["A", "B"]) as net:
        # a grandchild that leaves the process group: only the namespace sweep finds it
        p = net.popen("B", ["sh", "-c", "setsid sleep 60 & echo $!; exec sleep 60"], stdout=subprocess.PIPE,
                      text=True)
        grandchild = int(p.stdout.readline())
        q = net.popen("B", ["sleep", "60"])
        survivor = net.popen("A", ["sleep", "60"])
        fds = {pid: os.pidfd_open(pid) for pid in (p.pid, q.pid, grandchild)}
        try:
            killed = net.kill_host("B")
            assert set(fds) <= set(killed)
            assert all(exited(fd) for fd in fds.values())
            assert p.returncode == q.returncode == -signal.SIGKILL
            assert survivor.poll() is None
            # the host itself stays: processes can start there again, and it still reaches A
            assert net.run("B", ["ip", "-br", "addr", "show", "qsdc0"]).stdout.split()[2] == "198.18.0.2/24"
            a, b = bound(net, "A", 40008), bound(net, "B", 40008)
            assert first_answer(b, a, (net.address("A"), 40008), 10.0) is not None
        finally:
            for fd in fds.values():
                os.close(fd)


def test_popen_runs_in_the_host_namespace():
    with TestNetwork(["A", "B"], links={"B": LinkShape(delay_ms=1)}) as net:
        for host in net.hosts:
            out = net.run(host, ["ip", "-j", "addr", "show"]).stdout
            addrs = {a["local"] for link in json.loads(out) for a in link.get("addr_info", [])}
            assert addrs == {"127.0.0.1", net.address(host)}, (host, addrs)
        with pytest.raises(TypeError, match="preexec_fn"):
            net.popen("A", ["true"], preexec_fn=lambda: None)
        with pytest.raises(KeyError, match="no host 'Z'"):
            net.address("Z")


@pytest.mark.parametrize("fail", [False, True], ids=["clean-exit", "body-raises"])
def test_nothing_is_left_after_the_with_block(fail):
    links_before = root_links()
    pidfds, ns_ids = {}, []

    class Boom(Exception):
        pass

    try:
        with TestNetwork(["A", "B", "C"], links={"C": LinkShape(delay_ms=1, loss=0.01)}) as net:
            tag = net.tag
            procs = [net.popen(h, ["sleep", "60"]) for h in net.hosts]
            sh = net.popen("C", ["sh", "-c", "setsid sleep 60 & echo $!; exec sleep 60"], stdout=subprocess.PIPE,
                           text=True)
            escaped = int(sh.stdout.readline())
            relay = net._hosts["C"].relay.proc.pid
            for pid in [p.pid for p in procs] + [sh.pid, escaped, relay]:
                pidfds[pid] = os.pidfd_open(pid)
            net.socket("A").bind((net.address("A"), 40007))
            ns_ids = [os.stat(f"/var/run/netns/{name}").st_ino for name in harness_namespaces(tag)]
            assert len(ns_ids) == 4
            if fail:
                raise Boom()
    except Boom:
        assert fail
    try:
        assert harness_namespaces(tag) == []
        assert all(exited(fd) for fd in pidfds.values()), [p for p, fd in pidfds.items() if not exited(fd)]
        assert not (netns.LOCK_DIR / f"{tag}.lock").exists()
        assert not {name for name in root_links() - links_before if name.startswith("qsdc")}
        # no process (or thread) is left in any of the namespaces, so the kernel frees them
        held = set()
        for path in Path("/proc").glob("[0-9]*/task/[0-9]*/ns/net"):
            try:
                if os.stat(path).st_ino in ns_ids:
                    held.add(str(path))
            except OSError:
                pass
        assert not held
    finally:
        for fd in pidfds.values():
            os.close(fd)


def test_a_constructor_failing_halfway_removes_what_it_made(monkeypatch):
    relays = []

    def broken(self, timeout_s):
        relays.append(self.proc)
        raise NetnsError("injected: relay never ready")

    monkeypatch.setattr(netns._Relay, "wait_ready", broken)
    mine = f"{netns.NS_PREFIX}-{os.getpid()}x"
    before = {n for n in netns._netns_names() if n.startswith(mine)}
    with pytest.raises(NetnsError, match="injected"):
        TestNetwork(["A", "B"], links={"B": LinkShape(delay_ms=1)})
    assert {n for n in netns._netns_names() if n.startswith(mine)} == before
    assert relays and all(r.returncode is not None for r in relays)


def test_a_killed_harness_leaves_empty_namespaces_that_the_next_one_removes(tmp_path):
    script = textwrap.dedent("""
        import json, subprocess, sys, time
        from testbed.netns import LinkShape, TestNetwork
        net = TestNetwork(["A", "B"], links={"B": LinkShape(delay_ms=1)})
        sleeper = net.popen("A", ["sleep", "60"])
        print(json.dumps(dict(tag=net.tag, pids=[sleeper.pid, net._hosts["B"].relay.proc.pid])), flush=True)
        time.sleep(60)
    """)
    harness = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, text=True)
    fds = []
    try:
        line = harness.stdout.readline()
        assert line, "the harness subprocess died before it was ready"
        info = json.loads(line)
        fds = [os.pidfd_open(pid) for pid in info["pids"]]
        assert len(harness_namespaces(info["tag"])) == 3
        harness.send_signal(signal.SIGKILL)
        harness.wait(10)
        # the parent-death signal ends the popen'd process and the relay; wait for that event (bounded)
        assert select.select(fds, [], [], 10.0)[0] and all(select.select([fd], [], [], 10.0)[0] for fd in fds)
        # the namespaces outlive their killed harness until a reaper removes them: this one, or the constructor
        # of a TestNetwork that a concurrent test run starts meanwhile
        reaped = reap_stale()
        assert harness_namespaces(info["tag"]) == []
        assert all(name.startswith(f"{netns.NS_PREFIX}-") for name in reaped)
    finally:
        if harness.poll() is None:
            harness.kill()
            harness.wait(10)
        for fd in fds:
            os.close(fd)


def test_live_harnesses_are_not_reaped():
    with TestNetwork(["A"]) as first:
        reap_stale()
        with TestNetwork(["A"]) as second:
            assert first.tag != second.tag
            assert len(harness_namespaces(first.tag)) == 2
            assert first.run("A", ["true"]).returncode == 0


def test_bad_arguments_are_refused_before_anything_is_made():
    with pytest.raises(ValueError, match="unknown hosts"):
        TestNetwork(["A"], links={"B": LinkShape()})
    with pytest.raises(ValueError, match="duplicate"):
        TestNetwork(["A", "A"])
    with pytest.raises(ValueError, match="host name"):
        TestNetwork(["_switch"])
    with pytest.raises(ValueError, match="probability"):
        LinkShape(loss=1.5)


# ----------------------------------------------------------------------------------------------------------------
PING_PONG = textwrap.dedent("""
    import json, statistics, sys, time
    import rclpy
    from rclpy.context import Context
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from std_msgs.msg import String

    role, count, deadline_s = sys.argv[1], int(sys.argv[2]), float(sys.argv[3])
    ctx = Context()
    rclpy.init(context=ctx)
    node = rclpy.create_node(f"netns_{role}", context=ctx)
    executor = SingleThreadedExecutor(context=ctx)
    executor.add_node(node)
    qos = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)
    deadline = time.monotonic() + deadline_s
    if role == "echo":
        pub = node.create_publisher(String, "/netns/pong", qos)
        done = []
        def on_ping(msg):
            pub.publish(msg)
            if msg.data == "bye":
                done.append(1)
        node.create_subscription(String, "/netns/ping", on_ping, qos)
        while not done and time.monotonic() < deadline:
            executor.spin_once(timeout_sec=0.1)
        time.sleep(0.5)  # let the last pong leave
        print(json.dumps({"echo": "done" if done else "timeout"}), flush=True)
    else:
        pub = node.create_publisher(String, "/netns/ping", qos)
        got = {}
        node.create_subscription(String, "/netns/pong", lambda m: got.setdefault(m.data, time.monotonic()), qos)
        while (pub.get_subscription_count() < 1 or node.count_publishers("/netns/pong") < 1) \\
                and time.monotonic() < deadline:
            executor.spin_once(timeout_sec=0.05)
        matched = pub.get_subscription_count() >= 1 and node.count_publishers("/netns/pong") >= 1
        # both directions matched: the echo's pong writer may match our reader after we see it (a pong it
        # sends before that is lost to a volatile reader), so hello until one comes back
        while matched and "hello" not in got and time.monotonic() < deadline:
            pub.publish(String(data="hello"))
            until = time.monotonic() + 0.2
            while "hello" not in got and time.monotonic() < until:
                executor.spin_once(timeout_sec=0.01)
        rtts = []
        for k in range(count):
            sent = time.monotonic()
            pub.publish(String(data=str(k)))
            while str(k) not in got and time.monotonic() < min(deadline, sent + 5.0):
                executor.spin_once(timeout_sec=0.01)
            if str(k) in got:
                rtts.append(got[str(k)] - sent)
        pub.publish(String(data="bye"))
        end = time.monotonic() + 2.0
        while "bye" not in got and time.monotonic() < end:
            executor.spin_once(timeout_sec=0.05)
        print(json.dumps({"matched": matched, "answered": len(rtts),
                          "median_ms": 1e3 * statistics.median(rtts) if rtts else None}), flush=True)
    node.destroy_node()
    rclpy.shutdown(context=ctx)
""")


@pytest.mark.ros
def test_two_rclpy_processes_on_two_hosts_talk_across_the_relay(tmp_path):
    from qsdc_ros.ros.launch.isolation import free_domain

    python = Path(__file__).resolve().parents[2] / ".venv" / "bin" / "python"
    if not python.exists():
        python = Path(sys.executable)
    script = tmp_path / "ping_pong.py"
    script.write_text(PING_PONG)
    delay = 10.0
    with free_domain() as domain_id, \
            TestNetwork(["A", "C", "D"], links={"C": LinkShape(delay_ms=delay, seed=5)}) as net:
        env = ros_env(domain_id)
        net.set_link("D", up=False)  # D must stay alone: nothing reaches it through /dev/shm either
        echo_proc = net.popen("C", [str(python), str(script), "echo", "0", f"{deadline(60):.0f}"], env=env,
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        ping = net.popen("A", [str(python), str(script), "ping", "20", f"{deadline(60):.0f}"], env=env,
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        alone = net.popen("D", [str(python), str(script), "ping", "1", "4"], env=env,
                          stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        out, err = ping.communicate(timeout=deadline(90))
        assert ping.returncode == 0, err[-2000:]
        result = json.loads(out.strip().splitlines()[-1])
        print("ping-pong over DDS:", result)
        echo_out, echo_err = echo_proc.communicate(timeout=deadline(30))
        assert json.loads(echo_out.strip().splitlines()[-1]) == {"echo": "done"}, echo_err[-2000:]
        assert result["matched"] and result["answered"] == 20
        # >= 2 x delay: the samples crossed C's relay (UDP), not shared memory
        assert result["median_ms"] >= 2 * delay, result
        status = net.shape("C")
        assert status.to_switch.forwarded > 20 and status.to_host.forwarded > 20
        alone_out, alone_err = alone.communicate(timeout=deadline(30))
        assert json.loads(alone_out.strip().splitlines()[-1])["matched"] is False, alone_err[-2000:]


def _refused_sends(sock: socket.socket, to_cut, to_other, count: int = 300, size: int = 8000) -> tuple[int, int]:
    """Blocking sends with a 0.2 s limit (SO_SNDTIMEO): two datagrams of ``size`` bytes (six IP fragments, as
    Fast DDS sends several samples packed together) to the cut-off host for one to the other, until one to
    each timed out; how many to each did."""
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_SNDTIMEO, struct.pack("ll", 0, 200_000))
    refused = [0, 0]
    for k in range(count):
        try:
            sock.sendto(b"x" * size, to_other if k % 3 == 0 else to_cut)
        except BlockingIOError:
            refused[k % 3 == 0] += 1
            if all(refused):
                break
    return refused[0], refused[1]


def test_datagrams_for_a_forgotten_host_fill_the_sending_socket_unless_its_buffer_is_large():
    # The mechanism behind the 4 MiB UDP buffers of the multi-host Fast DDS profile
    # (qsdc_ros/ros/profiles/fastdds_hosts.xml): while the kernel resolves a cut-off host's address, the
    # datagrams for it wait in the neighbour queue (unres_qlen_bytes, 212992 bytes), charged to the socket
    # that sent them; a socket with the default buffer of the same size then blocks for every host.
    if int(Path("/proc/sys/net/core/wmem_max").read_text()) < 4 * 2 ** 20:
        pytest.skip("net.core.wmem_max is below 4 MiB: a socket cannot get the buffer this test compares")
    with TestNetwork(["A", "B", "C"]) as net:
        port = 40008
        a, b, c = bound(net, "A", port), bound(net, "B", port), bound(net, "C", port)
        large = bound(net, "A", port + 1)
        large.setsockopt(socket.SOL_SOCKET, socket.SO_SNDBUF, 4 * 2 ** 20)
        to_b, to_c = (net.address("B"), port), (net.address("C"), port)
        assert first_answer(a, c, to_c, 10.0) is not None and first_answer(a, b, to_b, 10.0) is not None
        net.set_link("C", up=False, forget=True)
        neigh = subprocess.run(["ip", "-n", net._hosts["A"].ns, "neigh", "show", "to", net.address("C")],
                               capture_output=True, text=True, check=True).stdout
        assert "lladdr" not in neigh, f"A still knows C's address: {neigh}"

        to_cut, to_other = _refused_sends(a, to_c, to_b)
        assert to_cut > 0 and to_other > 0, "the default buffer never filled"  # B is reachable all the while
        assert _refused_sends(large, to_c, to_b) == (0, 0)  # the queue drops its oldest before 4 MiB fill
        drain(b)
        large.sendto(b"for B", to_b)
        assert select.select([b], [], [], 5.0)[0] and b.recvfrom(100)[0] == b"for B"
