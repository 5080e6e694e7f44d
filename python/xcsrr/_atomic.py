# SPDX-License-Identifier: MIT
"""Atomic file writes: a temporary file in the target's folder, then a rename. The file
gets the mode a plain ``open(path, "w")`` would give it (0666 less the process umask),
not mkstemp's 0600."""

from __future__ import annotations

import os
import tempfile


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
    fd, tmp = tempfile.mkstemp(dir=d, prefix=prefix, suffix=suffix)
    try:
        with os.fdopen(fd, "wb") as f:
            os.fchmod(f.fileno(), 0o666 & ~_umask())
            f.write(data)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
