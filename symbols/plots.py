"""Figures of the symbol pipeline (matplotlib, Agg): a demonstration's segments, symbol regions on a map."""

from __future__ import annotations

from pathlib import Path
from typing import Mapping

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from ..planning.domains.corridor import CorridorMap  # noqa: E402


def plot_segments(demo, segments, path: Path) -> Path:
    """The twist of ``demo`` over time, coloured by learned skill, with the labelled phase ends dashed."""
    fig, axes = plt.subplots(2, 1, figsize=(9, 4.5), sharex=True)
    colours = plt.get_cmap("tab10")
    for ax, k, name in ((axes[0], 0, "v (m/s)"), (axes[1], 1, "omega (rad/s)")):
        for s in segments:
            ax.plot(demo.t_actions[s.start:s.end], demo.actions[s.start:s.end, k], color=colours(s.skill % 10),
                    label=f"skill {s.skill}")
        for t in (demo.label.phase_ends if demo.label is not None else ()):
            ax.axvline(t, color="k", linestyle="--", linewidth=0.8)
        ax.set_ylabel(name)
    handles, labels = axes[0].get_legend_handles_labels()
    unique = dict(zip(labels, handles))
    axes[0].legend(unique.values(), unique.keys(), loc="upper right", fontsize=8)
    axes[0].set_title(f"{demo.name}: {demo.instruction!r} (dashed: labelled phase ends)", fontsize=9)
    axes[1].set_xlabel("t (s)")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_regions(corridor: CorridorMap, poses: np.ndarray, fires: Mapping[str, np.ndarray], path: Path,
                 start=None) -> Path:
    """Each symbol's region on the map, one panel per symbol: an arrow per sampled pose where its classifier fires."""
    fig, axes = plt.subplots(1, len(fires), figsize=(4 * len(fires), 4.5), squeeze=False)
    colours = plt.get_cmap("tab10")
    for i, (ax, (symbol, mask)) in enumerate(zip(axes[0], fires.items())):
        for x0, y0, x1, y1 in corridor.segments:
            ax.plot([x0, x1], [y0, y1], "k-", linewidth=1.2)
        p = poses[mask]
        ax.quiver(p[:, 0], p[:, 1], np.cos(p[:, 2]), np.sin(p[:, 2]), color=colours(i % 10), scale=25, width=0.006)
        if start is not None:
            ax.plot(start[0], start[1], "k*", markersize=10)
        ax.set_aspect("equal")
        ax.set_title(f"{symbol}: {mask.sum()} of {len(poses)} poses", fontsize=9)
    fig.suptitle(f"symbol regions on {corridor.name} (star: the start)")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path
