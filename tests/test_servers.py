"""Every server pacro starts listens on loopback unless asked otherwise, as the OS reports it."""

import os
import threading
import time

import os_sockets
import pytest
from click.testing import CliRunner

from pacro.cli import main
from pacro.exceptions import ViewerBindError

pytestmark = pytest.mark.skipif(not os_sockets.AVAILABLE, reason="needs Linux's /proc/net/tcp")


def _viewer_sockets(monkeypatch=None, **kwargs) -> tuple[list[tuple[str, int]], str]:
    """Start the web viewer on the rotated model; the OS's listening sockets on its port."""
    from pacro.viz.view import view

    urls: list[str] = []
    errors: list[BaseException] = []
    stop = threading.Event()

    def target() -> None:
        try:
            view("rotated", web=True, on_url=urls.append, stop=stop, **kwargs)
        except BaseException as e:  # noqa: BLE001 - handed to the test thread
            errors.append(e)

    thread = threading.Thread(target=target, daemon=True)
    thread.start()
    try:
        give_up = time.monotonic() + 60
        while not urls and not errors and time.monotonic() < give_up:
            time.sleep(0.05)
        if errors:
            raise errors[0]
        assert urls, "the viewer never announced its URL"
        port = int(urls[0].rsplit(":", 1)[1].strip("/"))
        give_up = time.monotonic() + 10  # a viewer may bind in its thread after announcing
        while True:
            sockets = [s for s in os_sockets.listening([os.getpid()]) if s[1] == port]
            if sockets or time.monotonic() > give_up:
                return sockets, urls[0]
            time.sleep(0.05)
    finally:
        stop.set()
        thread.join(timeout=15)


def test_web_viewer_listens_on_loopback_only():
    sockets, url = _viewer_sockets()
    assert sockets, "no listening socket on the viewer's port"
    for address, _ in sockets:
        assert address not in ("0.0.0.0", "::"), f"the viewer listens on every interface: {sockets}"
        assert os_sockets.is_loopback(address), sockets
    assert url.startswith("http://127.0.0.1:")


@pytest.mark.skipif(not os_sockets.has_ipv6_loopback(), reason="no IPv6 loopback here")
def test_web_viewer_listens_on_the_host_asked_for():
    sockets, url = _viewer_sockets(host="::1")
    assert sockets and all(address == "::1" for address, _ in sockets), sockets
    assert url.startswith("http://[::1]:")


def test_a_viewer_seen_listening_elsewhere_is_refused_and_closed(monkeypatch):
    from pacro.viz import _studio_web

    # Studio asked for loopback, but the OS (as pacro reads it) shows a wildcard socket.
    monkeypatch.setattr(_studio_web, "listening_addresses", lambda port, pids=None: ["0.0.0.0"])
    before = threading.active_count()
    with pytest.raises(ViewerBindError, match="0.0.0.0"):
        _viewer_sockets()
    time.sleep(1)
    assert threading.active_count() <= before  # the viewer thread was closed, not left serving


def test_view_refuses_a_bad_host_in_one_line():
    result = CliRunner().invoke(main, ["view", "rotated", "--web", "--host", "my-laptop"])
    assert result.exit_code == 2
    assert result.output.count("\n") == 1 and "host" in result.output
    assert "Traceback" not in result.output


def test_view_refuses_a_busy_port_in_one_line():
    import socket

    with socket.socket() as busy:
        busy.bind(("127.0.0.1", 0))
        busy.listen()
        port = busy.getsockname()[1]
        result = CliRunner().invoke(main, ["view", "rotated", "--web", "--port", str(port)])
    assert result.exit_code == 2 and "port" in result.output and result.output.count("\n") == 1


def test_view_warns_once_when_opened_to_the_network(monkeypatch):
    import pacro.viz.view as view_module

    calls = {}

    def fake_view(target, *, host, on_url, **kwargs):  # no socket: only what the CLI says
        calls["host"] = host
        on_url(f"http://{host}:8080/")

    monkeypatch.setattr(view_module, "view", fake_view)
    wide = CliRunner().invoke(main, ["view", "rotated", "--web", "--host", "0.0.0.0"])
    assert wide.exit_code == 0 and calls["host"] == "0.0.0.0"
    assert wide.output.count("without authentication") == 1
    local = CliRunner().invoke(main, ["view", "rotated", "--web"])
    assert local.exit_code == 0 and calls["host"] == "127.0.0.1"
    assert "authentication" not in local.output


def _family_pids() -> list[int]:
    import psutil

    me = psutil.Process()
    return [me.pid, *(c.pid for c in me.children(recursive=True))]


def test_dask_cluster_and_client_listen_on_loopback_only(cluster):
    from pacro.experiments import DaskExecutor

    executor = DaskExecutor(cluster.scheduler_address)
    try:
        assert len(cluster.scheduler_info["workers"]) == 2
        sockets = os_sockets.listening(_family_pids())
    finally:
        executor.close()
    # scheduler (in this process), two nannies and two workers (child processes)
    assert len(sockets) >= 5, sockets
    assert all(os_sockets.is_loopback(a) for a, _ in sockets), sockets
