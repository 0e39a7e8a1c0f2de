"""Import pybullet without its build-time banner (stdout carries data in pipelines)."""

from __future__ import annotations

import os
import sys

_module = None


def _flush_c_stdout() -> None:
    try:
        import ctypes

        ctypes.CDLL(None).fflush(None)
    except (OSError, AttributeError):
        pass


def pybullet():
    """The pybullet module, imported once with file descriptors 1 and 2 on /dev/null."""
    global _module
    if _module is None:
        for stream in (sys.stdout, sys.stderr):
            if stream is not None:  # None: the shell closed it (console.guard_streams)
                stream.flush()
        saved = {fd: os.dup(fd) for fd in (1, 2)}
        null = os.open(os.devnull, os.O_WRONLY)
        try:
            for fd in saved:  # the build-time line is printed by C code, not through sys.std*
                os.dup2(null, fd)
            import pybullet as module
            _flush_c_stdout()  # C's stdout is buffered when not a terminal: empty it while redirected
        finally:
            for fd, copy in saved.items():
                os.dup2(copy, fd)
                os.close(copy)
            os.close(null)
        _module = module
    return _module
