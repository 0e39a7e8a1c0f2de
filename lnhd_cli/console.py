"""Messages and progress on stderr.

Messages (summaries, warnings) are printed unless --quiet, also to a redirected stderr
(a summary in a log file is useful); progress bars only on a terminal. With stderr
closed they are dropped: they never go to stdout, which carries data only.
"""

from __future__ import annotations

import os
import sys
import time
import warnings
from contextlib import contextmanager

from lnhd_cli.errors import LibraryWarning, encodable

_state = {"quiet": False}


def set_quiet(quiet: bool) -> None:
    """Silence (or restore) messages, warnings and progress for this process."""
    _state["quiet"] = quiet


def guard_streams() -> None:
    """Reopen closed standard descriptors (a shell's ``<&-``, ``>&-``, ``2>&-``) on /dev/null.

    Otherwise the next file the command opens takes the free number, and what is meant
    for stderr lands in an output. Python has set ``sys.stdin``/``sys.stdout``/``sys.stderr``
    to None for them, which stays so: data for a closed stdout and reading a closed stdin
    are refused (lnhd_cli.artifacts), messages for a closed stderr are dropped.
    """
    for fd, flags in ((0, os.O_RDONLY), (1, os.O_WRONLY), (2, os.O_WRONLY)):
        try:
            os.fstat(fd)
        except OSError:
            null = os.open(os.devnull, flags)
            if null != fd:
                os.dup2(null, fd)
                os.close(null)


def _line(text: str) -> None:
    stream = sys.stderr
    if stream is not None:  # print(file=None) would write to stdout
        print(encodable(text), file=stream)  # a file name that is not UTF-8 shows as \xNN


def message(text: str) -> None:
    """An informational line on stderr (suppressed by --quiet)."""
    if not _state["quiet"]:
        _line(text)


def warn(text: str) -> None:
    """A warning line on stderr: shown unless --quiet."""
    if not _state["quiet"]:
        _line(f"warning: {text}")


def show_library_warnings() -> None:
    """Show the library's :class:`LibraryWarning` (what PyBullet printed while loading a robot)
    as :func:`warn` lines, other warnings as Python shows them. Installed once per process."""
    shown = warnings.showwarning
    if getattr(shown, "lnhd", False):
        return

    def show(message, category, filename, lineno, file=None, line=None):
        if issubclass(category, LibraryWarning):
            warn(str(message))
        else:
            shown(message, category, filename, lineno, file, line)

    show.lnhd = True
    warnings.showwarning = show


def interactive() -> bool:
    """Is a person watching stderr (a terminal, and not --quiet)?"""
    return not _state["quiet"] and sys.stderr is not None and sys.stderr.isatty()


@contextmanager
def progress(description: str, total: float, *, lines: bool = False):
    """Yields ``advance(amount)``; a rich bar on a terminal, else nothing, or with ``lines``
    (for steps of minutes) one message per finished step with the time so far."""
    if not interactive():
        if not lines or _state["quiet"]:
            yield lambda amount=1: None
            return
        started, done = time.monotonic(), [0.0]

        def advance(amount=1):
            done[0] += amount
            message(f"{description}: {done[0]:g} of {total:g} done ({elapsed(started)})")

        yield advance
        return
    from rich.console import Console
    from rich.progress import BarColumn, Progress, TimeRemainingColumn, TextColumn

    bar = Progress(TextColumn("{task.description}"), BarColumn(),
                   TextColumn("{task.completed:.0f}/{task.total:.0f}"), TimeRemainingColumn(),
                   console=Console(stderr=True), transient=True)
    with bar:
        task = bar.add_task(description, total=total)
        yield lambda amount=1: bar.advance(task, amount)


def elapsed(started: float) -> str:
    """Minutes and seconds since ``started`` (a ``time.monotonic()`` reading): ``2 min 05 s``."""
    seconds = int(time.monotonic() - started)
    return f"{seconds // 60} min {seconds % 60:02d} s" if seconds >= 60 else f"{seconds} s"
