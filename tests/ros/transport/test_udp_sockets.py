"""The UDP receive buffers of a run's processes, and the kernel's count of what full ones dropped.

A recorder of hundreds of links that falls behind lets its participant's one UDP socket fill; the kernel then drops
what arrives, reliable QoS cannot resend as fast as it keeps dropping, and its writers leave unacknowledged (the
eavesdropper of mv-oberrhein lost 7-196 packets on 53-187 links a run with the system's 212992-byte buffers).
"""

import json
import os
import signal
import socket
import subprocess
import sys
import textwrap
import threading
import time
from pathlib import Path

import pytest

from qsdc_ros.ros.transport.discovery import HOSTS_PROFILE, LOCALHOST_PROFILE
from qsdc_ros.ros.transport.udp_sockets import (
    RMEM_MAX,
    dropped_datagrams,
    profile_receive_buffer,
    receive_buffer_shortfall,
    socket_inodes,
)

from helpers import wait_for
from timing import deadline

SOURCE_TREE = Path(__file__).resolve().parents[3]
SUPPORT = SOURCE_TREE / "tests" / "support"  # burst_peers.py, beside the timing.py it imports


def test_the_kernel_count_of_dropped_datagrams_is_read_for_the_sockets_this_process_holds():
    """A socket of 4 KiB (the kernel's floor) that nobody reads: what did not fit is counted, for this process only."""
    if dropped_datagrams() is None:
        pytest.skip("no /proc/net/udp here")
    before = dropped_datagrams()
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as full, \
            socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as sender:
        full.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4096)
        full.bind(("127.0.0.1", 0))
        sent = 200
        for _ in range(sent):
            sender.sendto(b"x" * 100, full.getsockname())
        dropped = dropped_datagrams() - before
        kept = 0
        full.setblocking(False)
        try:
            while full.recv(200):
                kept += 1
        except BlockingIOError:
            pass
    assert dropped > 0
    assert kept + dropped == sent  # every datagram either waited in the buffer or was counted as dropped
    assert dropped_datagrams(pid=2 ** 22 + 1) == 0  # no such process: it holds no socket


def test_both_profiles_ask_for_4_mib_receive_buffers():
    assert profile_receive_buffer(LOCALHOST_PROFILE) == profile_receive_buffer(HOSTS_PROFILE) == 4 * 2 ** 20


def test_a_kernel_cap_below_the_profiles_buffers_is_one_line_with_both_numbers(tmp_path):
    cap = tmp_path / "rmem_max"
    cap.write_text("212992\n")
    line = receive_buffer_shortfall(LOCALHOST_PROFILE, cap)
    assert "212992" in line and "4194304" in line and "\n" not in line
    cap.write_text(f"{4 * 2 ** 20}\n")
    assert receive_buffer_shortfall(LOCALHOST_PROFILE, cap) is None
    assert receive_buffer_shortfall(LOCALHOST_PROFILE, tmp_path / "missing") is None


@pytest.mark.ros
def test_a_process_of_a_run_on_one_host_gets_the_profiles_receive_buffers(ros_domain):
    """A node process with the run's discovery environment (the loopback profile): the sockets its participant
    receives on have the profile's buffers, as far as net.core.rmem_max lets them (the kernel doubles what is set)."""
    wanted = profile_receive_buffer(LOCALHOST_PROFILE)
    cap = int(RMEM_MAX.read_text()) if RMEM_MAX.exists() else 0
    default = int(Path("/proc/sys/net/core/rmem_default").read_text()) if RMEM_MAX.exists() else 0
    if min(wanted, cap) <= default:
        pytest.skip(f"net.core.rmem_max ({cap}) holds every buffer at the default here")
    domain_id, _ = ros_domain
    code = textwrap.dedent(f"""
        import json, os, socket
        from qsdc_ros.plan import build_plan
        from qsdc_ros.ros.transport.discovery import discovery_environment
        os.environ.update(discovery_environment(build_plan("three-node")))
        import rclpy
        from rclpy.context import Context
        ctx = Context()
        rclpy.init(context=ctx, domain_id={domain_id})
        node = rclpy.create_node("qsdc_buffer_probe", context=ctx)
        sizes = []
        for fd in os.listdir("/proc/self/fd"):
            try:
                target = os.readlink(f"/proc/self/fd/{{fd}}")
            except OSError:
                continue
            if target.startswith("socket:["):
                s = socket.socket(fileno=os.dup(int(fd)))
                if s.type == socket.SOCK_DGRAM:
                    sizes.append(s.getsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF))
                s.close()
        print(json.dumps(sizes))
        node.destroy_node()
        rclpy.shutdown(context=ctx)
    """)
    env = {k: v for k, v in os.environ.items() if not k.startswith(("FASTRTPS_", "FASTDDS_", "ROS_AUTOMATIC"))}
    env["PYTHONPATH"] = os.pathsep.join([str(SOURCE_TREE), *filter(None, [os.environ.get("PYTHONPATH")])])
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=deadline(120))
    assert out.returncode == 0, out.stderr
    sizes = json.loads(out.stdout.strip().splitlines()[-1])
    large = [s for s in sizes if s >= 2 * min(wanted, cap)]
    assert len(large) >= 2, sizes  # at least its discovery (metatraffic) and its user-data sockets


class Peer:
    """A process of tests/support/burst_peers.py whose stdout lines a thread collects."""

    def __init__(self, *args):
        env = {k: v for k, v in os.environ.items() if not k.startswith(("FASTRTPS_", "FASTDDS_", "ROS_AUTOMATIC"))}
        env["PYTHONPATH"] = os.pathsep.join([str(SOURCE_TREE), str(SUPPORT),
                                             *filter(None, [os.environ.get("PYTHONPATH")])])
        self.proc = subprocess.Popen([sys.executable, str(SUPPORT / "burst_peers.py"), *map(str, args)],
                                     env=env, stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
        self.lines: list[str] = []
        threading.Thread(target=lambda: self.lines.extend(line.strip() for line in self.proc.stdout),
                         daemon=True).start()

    def said(self, prefix: str):
        return next((line for line in self.lines if line.startswith(prefix)), None)

    def stop(self) -> None:
        if self.proc.poll() is None:
            self.proc.kill()
        self.proc.wait()


def rx_queue_bytes(pid: int) -> int:
    """Bytes waiting in the receive queues of the UDP sockets process ``pid`` holds (/proc/net/udp)."""
    inodes, total = socket_inodes(pid), 0
    for line in Path("/proc/net/udp").read_text().splitlines()[1:]:
        fields = line.split()
        if fields[9] in inodes:
            total += int(fields[4].split(":")[1], 16)
    return total


#: the longest the reader stays stopped (s): well inside Fast DDS's 20 s participant lease. A reader stopped
#: longer may, on waking, drop its writers' participant before it reads what they sent (their announcements wait
#: in the same queues): the whole burst is then lost to it. The writers' heartbeats to the stopped reader can keep
#: its queues changing for that long on a loaded machine (stopped 20.8 s, 4.4 MB queued, 0 received: a full suite)
STOP_LIMIT_S = 10.0


@pytest.mark.ros
@pytest.mark.slow
def test_a_reader_stopped_while_its_writers_send_a_burst_loses_nothing_and_drops_nothing(ros_domain):
    """The recorders' case in small: a keep-all reader of 100 topics, stopped (SIGSTOP) while their writers send 30
    packets each (3000 datagrams, a few MB in the kernel's accounting: far over the system's 212992-byte buffers),
    then let go. With the profile's buffers every datagram waits for it (the kernel drops none) and it receives
    all 3000, at once, with no resend."""
    if dropped_datagrams() is None:
        pytest.skip("no /proc/net/udp here")
    domain_id, _ = ros_domain
    topics, count = 100, 30
    reader = Peer("reader", topics, domain_id, count)
    writer = Peer("writer", topics, domain_id)
    try:
        wait_for("the writer matched every reader", lambda: writer.said("matched"), 120)
        wait_for("the reader matched every writer", lambda: reader.said("ready"), 120)
        os.kill(reader.proc.pid, signal.SIGSTOP)
        stopped = time.monotonic()
        try:
            writer.proc.stdin.write(f"go {count}\n")
            writer.proc.stdin.flush()
            wait_for("the writer sent its burst", lambda: writer.said("sent"), 120)
            last = {"bytes": -1, "since": time.monotonic()}

            def settled():  # the burst is in the reader's queues once they stop growing, or after STOP_LIMIT_S
                now = rx_queue_bytes(reader.proc.pid)
                if now != last["bytes"]:
                    last.update(bytes=now, since=time.monotonic())
                return time.monotonic() - last["since"] > 1.0 or time.monotonic() - stopped > STOP_LIMIT_S
            wait_for("the burst reached the stopped reader", settled, 60)
        finally:
            os.kill(reader.proc.pid, signal.SIGCONT)
            stopped = time.monotonic() - stopped
        # longer than the reader's own limit (240 s after it was ready), so a slow burst ends in its counts (what
        # it lost, what its sockets dropped) rather than in this deadline
        result = json.loads(wait_for("the reader's counts", lambda: reader.said("{"), 260))
    finally:
        writer.stop()
        reader.stop()
    received = sum(result["counts"].values())
    # the stop's length and what the reader's queues held when it was let go say which way a failure went
    assert (result["dropped"], received) == (0, topics * count), \
        f"stopped {stopped:.1f} s with {last['bytes']} bytes queued at its sockets"
    assert last["bytes"] > 2 * 212992  # what the system's default buffer could not have held
