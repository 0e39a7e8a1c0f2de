"""Import pybullet without its banner on stdout (stdout carries data in pipelines)."""

from __future__ import annotations

import os
import sys

_module = None


def pybullet():
    """The pybullet module, imported once with file descriptor 1 pointed at stderr."""
    global _module
    if _module is None:
        sys.stdout.flush()
        saved = os.dup(1)
        try:
            os.dup2(2, 1)  # the build-time line is printed by C code, not through sys.stdout
            import pybullet as module
        finally:
            os.dup2(saved, 1)
            os.close(saved)
        _module = module
    return _module
