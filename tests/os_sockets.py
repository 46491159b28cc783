"""Listening TCP sockets as the Linux kernel reports them (/proc/net/tcp, tcp6), not as pacro says.

Independent of pacro's own check (psutil), so a test built on it would catch that check lying.
"""

from __future__ import annotations

import ipaddress
import os
import socket
import struct
from pathlib import Path

LISTEN = "0A"
AVAILABLE = Path("/proc/net/tcp").exists()


def _address(hex_ip: str) -> str:
    raw = bytes.fromhex(hex_ip)
    # The kernel prints each 32-bit word in host byte order.
    words = struct.unpack(f"<{len(raw) // 4}I", raw)
    packed = b"".join(struct.pack(">I", w) for w in words)
    return str(ipaddress.ip_address(packed))


def _inodes(pids: list[int]) -> set[str]:
    inodes = set()
    for pid in pids:
        fd_dir = Path(f"/proc/{pid}/fd")
        for fd in fd_dir.iterdir() if fd_dir.exists() else []:
            try:
                target = os.readlink(fd)
            except OSError:  # closed meanwhile
                continue
            if target.startswith("socket:["):
                inodes.add(target[8:-1])
    return inodes


def _rows(tables: tuple[str, ...], inodes: set[str] | None):
    """(table, local address, port, state) of every socket in the kernel's tables."""
    for table in tables:
        path = Path(f"/proc/net/{table}")
        if not path.exists():
            continue
        for line in path.read_text().splitlines()[1:]:
            cols = line.split()
            local, state, inode = cols[1], cols[3], cols[9]
            if inodes is not None and inode not in inodes:
                continue
            hex_ip, hex_port = local.split(":")
            yield table, _address(hex_ip), int(hex_port, 16), state


def listening(pids: list[int] | None = None) -> list[tuple[str, int]]:
    """(address, port) of every listening TCP socket, or of those the processes ``pids`` own."""
    inodes = None if pids is None else _inodes(pids)
    return [(a, port) for _, a, port, state in _rows(("tcp", "tcp6"), inodes)
            if state == LISTEN]  # fmt: skip


def bound(pids: list[int]) -> list[tuple[str, str, int]]:
    """(table, address, port) of every TCP and UDP socket the processes ``pids`` own, any state
    (a UDP socket is bound without listening; a connected TCP socket has a local address too)."""
    return [(t, a, port) for t, a, port, _ in _rows(("tcp", "tcp6", "udp", "udp6"), _inodes(pids))]


def is_loopback(address: str) -> bool:
    ip = ipaddress.ip_address(address)
    if isinstance(ip, ipaddress.IPv6Address) and ip.ipv4_mapped is not None:
        ip = ip.ipv4_mapped
    return ip.is_loopback


def has_ipv6_loopback() -> bool:
    try:
        with socket.socket(socket.AF_INET6, socket.SOCK_STREAM) as s:
            s.bind(("::1", 0))
    except OSError:
        return False
    return True
