"""Start MuJoCo Studio's web viewer on one chosen interface, loopback unless asked otherwise.

Studio's web viewer has no authentication and, by default, listens on every interface. How to
change that depends on the mujoco version (pacro accepts the versions its suite runs on):

- mujoco >= 4.1: ``ViewerConfig.private`` binds loopback. That is the API used for the
  default, 127.0.0.1.
- mujoco 4.0: no such option; the viewer thread calls ``web_server.bind_public_socket("::",
  port)``. pacro replaces that function until the viewer has bound its socket (the viewer
  binds in its own thread after ``launch`` returns, so the replacement is held until then).

A specific non-loopback address (``--host``) goes through the same replacement on both. Whatever
the path, the listening socket is then read back from the operating system (psutil) and the
viewer is closed with a :class:`~pacro.exceptions.ViewerBindError` unless every listening
address on its port is the one asked for: a future Studio that binds elsewhere is refused, not
trusted.
"""

from __future__ import annotations

import dataclasses
import ipaddress
import threading
import time
from collections.abc import Iterable
from typing import Any

from ..exceptions import ParameterError, ViewerBindError

LOOPBACK = "127.0.0.1"
"""Where the web viewer listens by default: this machine only."""

_BIND_TIMEOUT_S = 30.0  # the viewer binds first thing in its thread; this is generous


def check_host(host: str) -> str:
    """The IP address to bind, validated (``localhost`` is ``127.0.0.1``).

    Raises:
        ParameterError: ``host`` is not an IP address.
    """
    if host == "localhost":
        return LOOPBACK
    try:
        return str(ipaddress.ip_address(host))
    except ValueError as e:
        raise ParameterError("host", host, "an IP address of this machine (127.0.0.1 or ::1: "
                             "this machine only; 0.0.0.0 or ::: every interface)") from e


def is_loopback(address: str) -> bool:
    """Whether ``address`` can be reached from this machine only (IPv4-mapped included)."""
    ip = ipaddress.ip_address(address.split("%")[0])
    if isinstance(ip, ipaddress.IPv6Address) and ip.ipv4_mapped is not None:
        ip = ip.ipv4_mapped
    return ip.is_loopback


def is_wildcard(address: str) -> bool:
    """Whether ``address`` means every interface (``0.0.0.0`` or ``::``)."""
    return ipaddress.ip_address(address).is_unspecified


def listening_addresses(port: int, pids: Iterable[int] | None = None) -> list[str]:
    """Local addresses of the TCP sockets listening on ``port``, as the OS reports them.

    Args:
        port: The TCP port.
        pids: Processes to look in (default: this one).
    """
    import psutil

    found = []
    for pid in pids or [None]:
        try:
            conns = psutil.Process(pid).net_connections(kind="inet")
        except psutil.Error:  # the process ended meanwhile
            continue
        found += [c.laddr.ip for c in conns
                  if c.status == psutil.CONN_LISTEN and c.laddr.port == port]  # fmt: skip
    return found


def url(host: str, port: int) -> str:
    """The URL a browser on this machine opens for a viewer bound to ``host``."""
    shown = LOOPBACK if is_wildcard(host) else host
    return f"http://[{shown}]:{port}/" if ":" in shown else f"http://{shown}:{port}/"


def launch(config_kwargs: dict[str, Any], plugins: list[Any], host: str) -> Any:
    """Launch Studio's web viewer listening on ``host`` only; return its handle.

    Args:
        config_kwargs: ``ViewerConfig`` fields (``http_port`` must be a fixed port).
        plugins: Studio plugins.
        host: Validated IP address (:func:`check_host`).

    Raises:
        ViewerBindError: This mujoco offers no way to choose the interface, the viewer did not
            bind in time, or the OS shows it listening anywhere but ``host``.
    """
    from mujoco.studio import launch_web, viewer_protocol

    port = int(config_kwargs["http_port"])
    fields = {f.name for f in dataclasses.fields(viewer_protocol.ViewerConfig)}
    if host == LOOPBACK and "private" in fields:  # mujoco >= 4.1: the documented option
        config = viewer_protocol.ViewerConfig(**config_kwargs, private=True)
        handle = launch_web.launch(config, plugins=plugins)
    else:
        handle = _launch_rebound(viewer_protocol.ViewerConfig(**config_kwargs), plugins, host)
    deadline = time.monotonic() + _BIND_TIMEOUT_S
    while not (addresses := listening_addresses(port)) and time.monotonic() < deadline:
        if not handle.is_running():
            break
        time.sleep(0.05)
    # Studio's private viewer takes ::1 where a host has no IPv4: any loopback is loopback.
    wanted = is_loopback if host == LOOPBACK else (lambda a: _same(a, host))
    if not addresses or not all(wanted(a) for a in addresses):
        handle.close()
        seen = ", ".join(addresses) or "no listening socket"
        raise ViewerBindError(host, f"the viewer's port {port} shows {seen}; refusing to serve")
    return handle


def _same(a: str, b: str) -> bool:
    return ipaddress.ip_address(a.split("%")[0]) == ipaddress.ip_address(b)


def _launch_rebound(config: Any, plugins: list[Any], host: str) -> Any:
    """Launch with ``web_server.bind_public_socket`` bound to ``host`` until the viewer binds."""
    from mujoco.studio import launch_web
    from mujoco.studio.web import web_server

    original = getattr(web_server, "bind_public_socket", None)
    if original is None:
        raise ViewerBindError(host, "this mujoco's Studio offers no way to choose the interface "
                              "(pacro supports the mujoco versions in its pyproject.toml)")
    bound = threading.Event()

    def bind(_host: str, port: int = 0) -> Any:  # Studio asks for "::"; pacro decides
        try:
            return original(host, port)
        finally:
            bound.set()

    web_server.bind_public_socket = bind
    try:
        handle = launch_web.launch(config, plugins=plugins)
        deadline = time.monotonic() + _BIND_TIMEOUT_S
        while not bound.wait(0.05) and handle.is_running() and time.monotonic() < deadline:
            pass
    finally:
        web_server.bind_public_socket = original
    if not bound.is_set():
        handle.close()
        raise ViewerBindError(host, "the viewer never called web_server.bind_public_socket; "
                              "this mujoco's Studio binds some other way")
    return handle
