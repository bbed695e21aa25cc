"""A picture of an episode in a planar world: its floors and walls, the robot's and the first block's paths (W frame)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .cleanup_scene import RGBA


def draw_episode(scenario, report, path: Path) -> None:
    """Save a top view of ``report`` (an :class:`~.episode.EpisodeReport` of ``scenario``) as a PNG at ``path``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    world = scenario.world_data
    fig, ax = plt.subplots(figsize=(6, 6))
    for colour, rect in world.floor_patches():
        rgba = [float(v) for v in RGBA.get(colour, "0.6 0.6 0.6 1").split()]
        ax.add_patch(plt.Rectangle((rect.cx - rect.half_length, rect.cy - rect.half_width), 2 * rect.half_length,
                                   2 * rect.half_width, color=rgba[:3], alpha=0.15))
    for rect in world.wall_rectangles():
        ax.add_patch(plt.Rectangle((rect.cx - rect.half_length, rect.cy - rect.half_width),
                                   2 * rect.half_length, 2 * rect.half_width, color="0.35"))
    traj = report.trajectory
    if len(traj):
        ax.plot(traj[:, 1], traj[:, 2], "-", color="tab:blue", lw=1.5, label="robot")
        ax.plot(traj[0, 1], traj[0, 2], "o", color="tab:blue")
        if np.isfinite(traj[:, 4]).all():
            ax.plot(traj[:, 4], traj[:, 5], "-", color="goldenrod", lw=2.5, label="block")
            ax.plot(traj[0, 4], traj[0, 5], "s", color="goldenrod")
    if report.perturbed_at is not None:
        ax.axhline(np.nan, color="red", label=f"block moved at {report.perturbed_at:.1f} s")
    xmin, ymin, xmax, ymax = world.bounds
    ax.set_aspect("equal")
    ax.set_xlim(xmin - 0.05, xmax + 0.05)
    ax.set_ylim(ymin - 0.05, ymax + 0.05)
    tasks = "; ".join(str(t.spec) for t in report.tasks)
    ax.set_title(f"{tasks}: {'success' if report.success else 'failure'} in {report.sim_s:.1f} s", fontsize=9)
    ax.legend(loc="upper left", fontsize=8)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)
