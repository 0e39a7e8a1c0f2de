"""Import pybullet without its build-time banner, and keep what its C code prints while it
loads a robot off stdout (stdout carries data in pipelines): PyBullet writes its warnings
("No inertial data for link ...", a mesh it cannot read) to file descriptor 1, below
Python's sys.stdout, so only moving that descriptor keeps them off it."""

from __future__ import annotations

import os
import re
import sys
import tempfile
import warnings
from contextlib import contextmanager

from lnhd_cli.errors import LibraryWarning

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


@contextmanager
def c_output_captured():
    """Inside the block, what C code writes to file descriptor 1 goes to a file instead; yields
    a list that holds that text after the block (empty if fd 1 is closed: nothing to move)."""
    said: list[str] = []
    if sys.stdout is not None:
        sys.stdout.flush()
    try:
        saved = os.dup(1)
    except OSError:
        yield said
        return
    with tempfile.TemporaryFile() as capture:
        _flush_c_stdout()
        os.dup2(capture.fileno(), 1)
        try:
            yield said
        finally:
            _flush_c_stdout()  # C's buffered stdout into the capture before fd 1 goes back
            os.dup2(saved, 1)
            os.close(saved)
            capture.seek(0)
            said.append(capture.read().decode("utf-8", "replace"))


_SOURCE_TAG = re.compile(r"b3(?:Warning|Error|Printf)\[[^\]]*\]:\s*|b3Printf:\s*")


def c_output_summary(said: list[str]) -> str:
    """What PyBullet printed (:func:`c_output_captured`) as one line: its messages without
    their C source locations, in order, repeats counted ("" if it printed nothing)."""
    text = "".join(said)
    lines = [" ".join(line.split()) for line in _SOURCE_TAG.sub("\n", text).splitlines()]
    counted: dict[str, int] = {}
    for line in lines:
        if line:
            counted[line] = counted.get(line, 0) + 1
    return "; ".join(line if n == 1 else f"{line} ({n} times)" for line, n in counted.items())


def report_c_output(said: list[str], doing: str) -> None:
    """What PyBullet printed while ``doing`` something, as one :class:`LibraryWarning` (the
    command line shows it as one ``warning:`` line on stderr, unless told to be quiet; a
    process shows each text once)."""
    summary = c_output_summary(said)
    if summary:
        warnings.warn(f"pybullet, {doing}: {summary}", LibraryWarning, stacklevel=2)
