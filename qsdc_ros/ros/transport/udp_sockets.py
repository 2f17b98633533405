"""What the kernel did with a process's UDP sockets: the datagrams it dropped because a receive buffer was full,
and the cap it puts on the receive buffers a Fast DDS profile asks for. Linux ``/proc`` only; no rclpy here.

A DDS participant receives all the user data of its readers through one UDP socket. A process that falls behind
(a recorder of hundreds of topics on a loaded host) lets that socket fill, and the kernel then drops every
datagram that arrives (``RcvbufErrors`` in ``/proc/net/snmp``, the ``drops`` column of ``/proc/net/udp``).
Reliable QoS resends a dropped sample only after the reader asks for it again, and a reader that keeps dropping
falls further behind with every step, until its writers leave without their acknowledgements: what they sent
last is then lost for good.
"""

from __future__ import annotations

import os
import xml.etree.ElementTree as ET
from pathlib import Path

#: the kernel's tables of UDP sockets (IPv4, IPv6)
UDP_TABLES = (Path("/proc/net/udp"), Path("/proc/net/udp6"))
#: the largest receive buffer (bytes) a process may set without privileges beyond its own (SO_RCVBUF)
RMEM_MAX = Path("/proc/sys/net/core/rmem_max")
_NS = {"f": "http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles"}


def socket_inodes(pid: int | str = "self") -> set[str]:
    """The inodes of the sockets process ``pid`` holds open (empty if it is gone or not ours to read)."""
    fd_dir = Path(f"/proc/{pid}/fd")
    inodes: set[str] = set()
    try:
        names = os.listdir(fd_dir)
    except OSError:
        return inodes
    for name in names:
        try:
            target = os.readlink(fd_dir / name)
        except OSError:  # closed meanwhile
            continue
        if target.startswith("socket:["):
            inodes.add(target[len("socket:["):-1])
    return inodes


def dropped_datagrams(pid: int | str = "self", tables=UDP_TABLES) -> int | None:
    """Datagrams the kernel dropped on the UDP sockets process ``pid`` holds now (their receive buffers were full),
    summed over the sockets' lives; None where ``/proc/net/udp`` is missing (not Linux)."""
    inodes, total, found = socket_inodes(pid), 0, False
    for table in tables:
        try:
            lines = Path(table).read_text().splitlines()[1:]
        except OSError:
            continue
        found = True
        for line in lines:
            fields = line.split()
            # sl local rem st tx:rx tr:when retrnsmt uid timeout inode ref pointer drops
            if len(fields) >= 13 and fields[9] in inodes:
                total += int(fields[-1])
    return total if found else None


def profile_receive_buffer(profile) -> int | None:
    """The largest UDP ``receiveBufferSize`` (bytes) a Fast DDS XML profile asks for; None if it sets none."""
    sizes = [int(e.text) for e in ET.parse(profile).getroot().iterfind(".//f:receiveBufferSize", _NS) if e.text]
    return max(sizes) if sizes else None


def receive_buffer_shortfall(profile, rmem_max=RMEM_MAX) -> str | None:
    """One line when the kernel caps UDP receive buffers below what ``profile`` asks for (the request is then
    cut to ``net.core.rmem_max`` without an error, and a recorder that falls behind drops datagrams); None when
    it does not, or either is unknown."""
    wanted = profile_receive_buffer(profile)
    try:
        cap = int(Path(rmem_max).read_text().split()[0])
    except (OSError, ValueError, IndexError):
        return None
    if wanted is None or cap >= wanted:
        return None
    return (f"net.core.rmem_max is {cap} bytes, below the {wanted} the Fast DDS profile {Path(profile).name} asks "
            f"for its UDP receive buffers: a recorder or eavesdropper that falls behind may lose packets "
            f"(raise it: sysctl -w net.core.rmem_max={wanted})")
