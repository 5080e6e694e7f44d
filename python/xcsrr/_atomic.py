# SPDX-License-Identifier: MIT
"""Atomic file writes: a temporary file in the target's folder, then a rename. The file
gets the mode a plain ``open(path, "w")`` would give it (0666 less the process umask),
not mkstemp's 0600. And bounded reads: a regular file of at most a given size, refused
(ValueError) before any read when it is a FIFO, a device or a folder."""

from __future__ import annotations

import errno
import os
import stat
import tempfile
from typing import Optional


def _umask() -> int:
    """The process umask, read without changing it where the system tells it (Linux's
    /proc/self/status); elsewhere set and restored at once."""
    try:
        with open("/proc/self/status") as f:
            for line in f:
                if line.startswith("Umask:"):
                    return int(line.split()[1], 8)
    except (OSError, ValueError, IndexError):
        pass
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def atomic_write(path, data: bytes, prefix: str = ".tmp-", suffix: str = "") -> None:
    """Write ``data`` to ``path`` so that readers see the old file or the new one, never
    a part (the temporary file is removed if anything fails). The file's mode is
    0666 & ~umask, as for any file the process creates."""
    path = os.fspath(path)
    d = os.path.dirname(os.path.abspath(path))
    try:
        fd, tmp = tempfile.mkstemp(dir=d, prefix=prefix, suffix=suffix)
    except OSError as exc:
        raise _naming(exc, path) from None
    try:
        with os.fdopen(fd, "wb") as f:
            os.fchmod(f.fileno(), 0o666 & ~_umask())
            f.write(data)
        os.replace(tmp, path)
    except BaseException as exc:
        if os.path.exists(tmp):
            os.unlink(tmp)
        if isinstance(exc, OSError):
            raise _naming(exc, path) from None
        raise


def _naming(exc: OSError, path: str) -> OSError:
    """``exc`` as the same kind of error about ``path`` (the temporary file is an
    implementation detail): "[Errno 13] Permission denied: 'out/agent.xcsrr'"."""
    if os.path.isdir(path):
        return IsADirectoryError(errno.EISDIR, "Is a directory", path)
    return type(exc)(exc.errno, exc.strerror, path) if exc.errno else OSError(str(exc))


class NotRegularFile(ValueError):
    """The path names a folder, a FIFO, a device or a socket, not a regular file."""


def _kind(mode: int) -> str:
    for test, name in ((stat.S_ISDIR, "a folder"), (stat.S_ISFIFO, "a FIFO"),
                       (stat.S_ISCHR, "a character device"), (stat.S_ISBLK, "a block device"),
                       (stat.S_ISSOCK, "a socket")):
        if test(mode):
            return name
    return "not a regular file"


def open_regular(path, what: str = "file", limit: Optional[int] = None):
    """``path`` opened for binary reading, and its size: a regular file (symbolic links
    followed) of at most ``limit`` bytes. The file type is checked before the open and
    again on the open descriptor, which is opened non-blocking (a FIFO put in the way
    between the two does not block); NotRegularFile or ValueError otherwise."""
    path = os.fspath(path)
    mode = os.stat(path).st_mode
    if not stat.S_ISREG(mode):
        raise NotRegularFile(f"{what} {path} is {_kind(mode)}, not a regular file")
    fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_CLOEXEC", 0))
    try:
        st = os.fstat(fd)
        if not stat.S_ISREG(st.st_mode):
            raise NotRegularFile(f"{what} {path} is {_kind(st.st_mode)}, not a regular file")
        if limit is not None and st.st_size > limit:
            raise ValueError(f"{what} {path} has {st.st_size} bytes, more than the "
                             f"{limit} such a file can hold")
        if hasattr(os, "set_blocking"):
            os.set_blocking(fd, True)
        return os.fdopen(fd, "rb"), st.st_size
    except BaseException:
        os.close(fd)
        raise


def read_regular(path, what: str = "file", limit: Optional[int] = None) -> bytes:
    """The bytes of a regular file of at most ``limit`` bytes (``open_regular``): a file
    that grows while it is read is cut at the limit and refused."""
    f, size = open_regular(path, what, limit)
    with f:
        data = f.read() if limit is None else f.read(limit + 1)
    if limit is not None and len(data) > limit:
        raise ValueError(f"{what} {os.fspath(path)} has more than the {limit} bytes such a "
                         "file can hold")
    return data
