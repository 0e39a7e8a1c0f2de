"""Where the shipped rules, logs, scenarios and robot are."""

from __future__ import annotations

from pathlib import Path

_ROOT = Path(__file__).resolve().parent.parent


def shipped_path(relative: str) -> Path:
    """The shipped file ``relative`` (for example ``rules/sagittal_expert.yaml``)."""
    return _ROOT / relative
