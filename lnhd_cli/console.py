"""Messages and progress on stderr.

Messages (summaries, warnings) are printed unless --quiet, also to a redirected stderr
(a summary in a log file is useful); progress bars only on a terminal.
"""

from __future__ import annotations

import sys
from contextlib import contextmanager

_state = {"quiet": False}


def set_quiet(quiet: bool) -> None:
    """Silence (or restore) messages, warnings and progress for this process."""
    _state["quiet"] = quiet


def message(text: str) -> None:
    """An informational line on stderr (suppressed by --quiet)."""
    if not _state["quiet"]:
        print(text, file=sys.stderr)


def warn(text: str) -> None:
    """A warning line on stderr: shown unless --quiet."""
    if not _state["quiet"]:
        print(f"warning: {text}", file=sys.stderr)


def interactive() -> bool:
    """Is a person watching stderr (a terminal, and not --quiet)?"""
    return not _state["quiet"] and sys.stderr.isatty()


@contextmanager
def progress(description: str, total: float):
    """Yields ``advance(amount)``; a rich bar on a terminal, nothing otherwise."""
    if not interactive():
        yield lambda amount=1: None
        return
    from rich.console import Console
    from rich.progress import BarColumn, Progress, TimeRemainingColumn, TextColumn

    bar = Progress(TextColumn("{task.description}"), BarColumn(),
                   TextColumn("{task.completed:.0f}/{task.total:.0f}"), TimeRemainingColumn(),
                   console=Console(stderr=True), transient=True)
    with bar:
        task = bar.add_task(description, total=total)
        yield lambda amount=1: bar.advance(task, amount)
