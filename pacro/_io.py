"""File helpers used across pacro: atomic writes and checks of output locations."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

__all__ = ["check_writable_dir", "check_writable_file", "write_atomic"]


def _umask() -> int:
    """The process's umask (read without changing it where Linux tells it)."""
    try:
        for line in Path("/proc/self/status").read_text().splitlines():
            if line.startswith("Umask:"):
                return int(line.split()[1], 8)
    except (OSError, ValueError):
        pass
    mask = os.umask(0o022)  # elsewhere: set and restore
    os.umask(mask)
    return mask


def write_atomic(path: str | os.PathLike, data: str | bytes) -> None:
    """Write a file through a temporary file and a rename, so it is never half-written.

    The file gets the mode any new file gets (0666 less the umask), not the temporary
    file's private 0600, so a page or a record can be served and shared.

    Args:
        path: The file; missing parent directories are created.
        data: Text (UTF-8 encoded) or bytes.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data.encode() if isinstance(data, str) else data)
        os.chmod(tmp, 0o666 & ~_umask())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def check_writable_dir(path: str | os.PathLike) -> None:
    """Prove that files can be written into ``path``, before long work starts.

    Missing folders are created for the test and removed again, so a check leaves nothing.

    Raises:
        OutputError: It cannot be created or written; the message says why.
    """
    from .exceptions import OutputError

    path = Path(path).absolute()
    missing = []
    for parent in (path, *path.parents):
        if parent.exists():
            break
        missing.append(parent)
    try:
        path.mkdir(parents=True, exist_ok=True)
        fd, probe = tempfile.mkstemp(dir=path, prefix=".pacro-write-test.")
        os.close(fd)
        os.unlink(probe)
    except OSError as e:
        raise OutputError(str(path), f"cannot write here ({e.strerror or e})") from e
    finally:
        for folder in missing:  # deepest first
            try:
                folder.rmdir()
            except OSError:
                pass


def check_writable_file(path: str | os.PathLike) -> None:
    """Prove that ``path`` can be written (its folder exists or can be made, and is writable).

    Raises:
        OutputError: It cannot be written; the message says why.
    """
    from .exceptions import OutputError

    path = Path(path)
    if path.is_dir():
        raise OutputError(str(path), "is a directory, not a file")
    if path.exists() and not os.access(path, os.W_OK):
        raise OutputError(str(path), "cannot write here (permission denied)")
    check_writable_dir(path.parent if str(path.parent) else Path("."))
