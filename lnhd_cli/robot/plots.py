"""Plots of a walk: desired against measured ZMP in both planes, contact phases shaded."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from lnhd_cli.artifacts import atomic_write


def pyplot():
    """matplotlib's pyplot on the Agg backend (no screen needed), imported on first use."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def save_figure(fig, path: str | Path) -> None:
    """PNG without a timestamp (same figure, same bytes), written atomically; closes ``fig``."""
    import io

    plt = pyplot()
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=110, metadata={"Software": None})
    plt.close(fig)
    atomic_write(path, buffer.getvalue())


def shade_support(ax, time, support):
    """Light bands: left-foot support, right-foot support; white: double support."""
    colours = {1: ("#d8e6f5", "left foot only"), 2: ("#f5e2d8", "right foot only")}
    start = 0
    for k in range(1, len(time) + 1):
        if k == len(time) or support[k] != support[start]:
            if support[start] in colours:
                colour, _ = colours[support[start]]
                ax.axvspan(time[start], time[min(k, len(time) - 1)], color=colour, lw=0)
            start = k


def zmp_figure(path: str | Path, runs: list[tuple[str, np.ndarray]], columns: list[str],
               title: str) -> None:
    """One panel per plane; ``runs`` are (label, trajectory rows) drawn over one desired path."""
    plt = pyplot()
    col = {name: i for i, name in enumerate(columns)}
    fig, axes = plt.subplots(2, 1, figsize=(10, 6.5), sharex=True)
    first = runs[0][1]
    time = first[:, col["time"]]
    styles = ["-", "-", "-", "-"]
    colours = ["#c0392b", "#2471a3", "#229954", "#7d3c98"]
    for ax, plane, name in ((axes[0], "x", "sagittal (x)"), (axes[1], "y", "frontal (y)")):
        shade_support(ax, time, first[:, col["support"]].astype(int))
        ax.plot(time, first[:, col[f"zmp_ref_{plane}"]] * 100, color="black", lw=1.6,
                label="desired ZMP")
        for (label, rows), style, colour in zip(runs, styles, colours):
            ax.plot(rows[:, col["time"]], rows[:, col[f"zmp_{plane}"]] * 100, style, lw=1.0,
                    color=colour, label=f"measured ZMP, {label}")
        ax.set_ylabel(f"{name} ZMP (cm)")
        ax.grid(alpha=0.3)
    axes[1].set_xlabel("time (s)")
    from matplotlib.patches import Patch

    handles, labels = axes[0].get_legend_handles_labels()
    handles += [Patch(color="#d8e6f5", label="left foot only"),
                Patch(color="#f5e2d8", label="right foot only")]
    axes[0].legend(handles=handles, loc="upper left", fontsize=8, ncol=2)
    axes[0].set_title(title)
    fig.tight_layout()
    save_figure(fig, path)
