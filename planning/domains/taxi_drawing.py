"""A picture of a Taxi episode: Dietterich's map, the coloured locations and the taxi's path.

Kept apart from the domain (:mod:`.taxi`) so the model needs no plotting
library; matplotlib is imported only when a picture is drawn.
"""

from __future__ import annotations

from typing import Sequence

import numpy as np

from ..oomdp import OOState
from .taxi import HEIGHT, LOCATION_CELLS, LOCATION_NAMES, LOCATIONS, RIDING, WIDTH, TaxiDomain, open_east


def draw(domain: TaxiDomain, trajectory: Sequence[OOState], path: str) -> None:
    """Save a PNG of the map (walls, coloured locations) and the taxi's path over ``trajectory``.

    The path is drawn dashed while the passenger waits and solid while they
    ride; the destination of the last state is ringed.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Rectangle

    fig, ax = plt.subplots(figsize=(4.2, 4.2))
    colours = {"red": "#d62728", "green": "#2ca02c", "yellow": "#e5c300", "blue": "#1f77b4"}
    for name, colour, x, y in LOCATIONS:
        ax.add_patch(Rectangle((x, y), 1, 1, color=colours[colour], alpha=0.35, lw=0))
        ax.text(x + 0.12, y + 0.8, name, fontsize=11, weight="bold", color=colours[colour])
    for i in range(WIDTH + 1):
        ax.plot([i, i], [0, HEIGHT], color="#cccccc", lw=0.6, zorder=1)
        ax.plot([0, WIDTH], [i, i], color="#cccccc", lw=0.6, zorder=1)
    for x in range(WIDTH - 1):
        for y in range(HEIGHT):
            if not open_east(x, y):
                ax.plot([x + 1, x + 1], [y, y + 1], color="black", lw=4, zorder=3)
    ax.add_patch(Rectangle((0, 0), WIDTH, HEIGHT, fill=False, lw=4, zorder=3))
    keys = [domain.key(s) for s in trajectory]
    if keys:
        jitter = np.linspace(-0.12, 0.12, max(len(keys), 2))
        pts = np.array([(k[0] + 0.5 + j, k[1] + 0.5 + j) for k, j in zip(keys, jitter)])
        riding = np.array([k[2] == RIDING for k in keys])
        for i in range(len(keys) - 1):
            ax.plot(pts[i:i + 2, 0], pts[i:i + 2, 1], color="black", lw=2 if riding[i + 1] else 1.2,
                    ls="-" if riding[i + 1] else "--", zorder=4)
        ax.plot(*pts[0], marker="o", ms=9, color="white", mec="black", zorder=5)
        ax.plot(*pts[-1], marker="s", ms=9, color="black", zorder=5)
        dx, dy = LOCATION_CELLS[keys[-1][3]]
        ax.add_patch(Rectangle((dx + 0.05, dy + 0.05), 0.9, 0.9, fill=False, lw=2.5, ls=":", ec="black", zorder=4))
        start, first, last = keys[0], LOCATION_NAMES[keys[0][3]], LOCATION_NAMES[keys[-1][3]]
        where = LOCATION_NAMES[start[2]] if start[2] < RIDING else "the taxi"
        title = f"{len(keys) - 1} steps; passenger at {where} for {first}"
        if last != first:
            title += f", changed to {last}"
        ax.set_title(title, fontsize=10)
    ax.set_xlim(-0.05, WIDTH + 0.05)
    ax.set_ylim(-0.05, HEIGHT + 0.05)
    ax.set_aspect("equal")
    ax.set_xticks([i + 0.5 for i in range(WIDTH)], [str(i) for i in range(WIDTH)])
    ax.set_yticks([i + 0.5 for i in range(HEIGHT)], [str(i) for i in range(HEIGHT)])
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
