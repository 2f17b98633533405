"""The live view: a running system served to the Foxglove app over the Foxglove WebSocket protocol.

``qsdc run ... --engine ros --foxglove [[HOST:]PORT]`` has the run recorder
serve, besides recording them, the topics it records (measurements, commands
with the DERs' telemetry, plant state, ``/clock``, ``/diagnostics``) with the
``foxglove-sdk`` server: one channel per topic, ``cdr`` messages with the
``ros2msg`` schema the bag carries, so a layout made for a recording works
live too. The recorder already holds every message as CDR bytes, so serving
costs no DDS reader of its own (about 1 µs per message while no client
listens). Clients connect to ``ws://HOST:PORT`` offering the subprotocol
``foxglove.sdk.v1`` (the Foxglove app does).
"""

from __future__ import annotations

import socket

from ...plan.model import parse_foxglove
from ..transport.message_types import message_definition

__all__ = ["LiveView", "check_address", "parse_foxglove"]


def check_address(address: str) -> None:
    """ValueError naming the address when nothing can serve on ``HOST:PORT`` (a port in use, say)."""
    host, _, port = address.rpartition(":")
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as probe:
        try:
            probe.bind((host, int(port)))
        except OSError as exc:
            raise ValueError(f"--foxglove: cannot serve on {address}: {exc.strerror or exc}") from None


class LiveView:
    """A Foxglove WebSocket server with one channel per topic; :meth:`log` forwards a message's CDR bytes.

    Parameters
    ----------
    address : str
        ``HOST:PORT`` to serve on (port 0: any free one, see :attr:`port`).
    topics : list of (topic, type)
        What to serve, e.g. ``("/qsdc/plant/state", "qsdc_msgs/msg/PlantState")``.
    name : str
        The server name clients show.
    """

    def __init__(self, address: str, topics: list[tuple[str, str]], name: str = "qsdc"):
        import foxglove

        host, _, port = address.rpartition(":")
        self.host = host
        self.context = foxglove.Context()
        try:
            self.server = foxglove.start_server(name=name, host=host, port=int(port), context=self.context)
        except Exception as exc:
            raise ValueError(f"--foxglove: cannot serve on {address}: {exc}") from None
        schemas = {t: foxglove.Schema(name=t, encoding="ros2msg", data=message_definition(t).encode())
                   for t in {type_name for _, type_name in topics}}
        self.channels = {topic: foxglove.Channel(topic, message_encoding="cdr", schema=schemas[type_name],
                                                 context=self.context) for topic, type_name in topics}

    @property
    def port(self) -> int:
        """The port the server listens on."""
        return self.server.port

    @property
    def url(self) -> str:
        """What a Foxglove client connects to."""
        return f"ws://{self.host}:{self.port}"

    def log(self, topic: str, data: bytes, log_time_ns: int) -> None:
        """Serve one message of ``topic`` (CDR bytes) to the clients subscribed to it."""
        self.channels[topic].log(data, log_time=log_time_ns)

    def close(self) -> None:
        """Stop the server (clients see the connection close)."""
        self.server.stop()


def free_port(host: str = "127.0.0.1") -> int:
    """A TCP port free on ``host`` right now (for tests and examples)."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as probe:
        probe.bind((host, 0))
        return probe.getsockname()[1]
