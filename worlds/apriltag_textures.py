"""AprilTag tag36h11 images and textured tag meshes, generated offline.

A tag36h11 code is 36 bits laid out in a 6 x 6 data grid inside a 1-cell
black border and a 1-cell white border: 10 x 10 cells in all, 8 x 8 cells
to the outer edge of the black border (Olson 2011; Wang & Olson 2016).  The
codes and the bit layout below are the first entries of `tag36h11.c` of
https://github.com/AprilRobotics/apriltag (BSD 2-clause, University of
Michigan); bit i (most significant first) is cell (x, y) = _BIT_X[i],
_BIT_Y[i] of the 8 x 8 grid inside the white border, white when set.

`write_tag_assets` writes, per id, a PNG texture and an OBJ + MTL (map_Kd)
of a thin square tile of edge 1 with the printed face at z = 0 facing +z;
image right is the tile's +x and image up its +y.  The committed files under
models/tags/ are its output: `python -m groundplan.worlds.apriltag_textures`.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from PIL import Image

TAG36H11_CODES = (
    0x0000000D7E00984B, 0x0000000DDA664CA7, 0x0000000DC4A1C821, 0x0000000E17B470E9,
    0x0000000EF91D01B1, 0x0000000F429CDD73, 0x000000005DA29225, 0x00000001106CBA43,
    0x0000000223BED79D, 0x000000021F51213C, 0x000000033EB19CA6, 0x00000003F76EB0F8,
    0x0000000469A97414, 0x000000045DCFE0B0, 0x00000004A6465F72, 0x000000051801DB96,
)
_BIT_X = (1, 2, 3, 4, 5, 2, 3, 4, 3, 6, 6, 6, 6, 6, 5, 5, 5, 4, 6, 5, 4, 3, 2, 5, 4, 3, 4, 1, 1, 1, 1, 1, 2, 2, 2, 3)
_BIT_Y = (1, 1, 1, 1, 1, 2, 2, 2, 3, 1, 2, 3, 4, 5, 2, 3, 4, 3, 6, 6, 6, 6, 6, 5, 5, 5, 4, 6, 5, 4, 3, 2, 5, 4, 3, 4)
TOTAL_CELLS = 10
BORDER_CELLS = 8  # cells across the outer edge of the black border: the tag size of the pose estimate
TILE_THICKNESS = 1.0 / 80  # of the unit tile: 1 mm on an 8 cm tag
TAGS_DIR = Path(__file__).resolve().parent.parent / "models" / "tags"


def tag36h11_cells(tag_id: int) -> np.ndarray:
    """The 10 x 10 cells of tag `tag_id` (row 0 at the top), 255 white, 0 black."""
    if not 0 <= tag_id < len(TAG36H11_CODES):
        raise ValueError(f"tag36h11 id {tag_id} is not embedded (ids 0..{len(TAG36H11_CODES) - 1})")
    cells = np.full((TOTAL_CELLS, TOTAL_CELLS), 255, dtype=np.uint8)
    cells[1:-1, 1:-1] = 0
    code = TAG36H11_CODES[tag_id]
    for i, (x, y) in enumerate(zip(_BIT_X, _BIT_Y)):
        if code >> (35 - i) & 1:
            cells[1 + y, 1 + x] = 255
    return cells


def tag36h11_image(tag_id: int, pixels_per_cell: int = 16) -> np.ndarray:
    """Tag `tag_id` as a grayscale image, each cell a block of pixels_per_cell^2 pixels."""
    return np.kron(tag36h11_cells(tag_id), np.ones((pixels_per_cell, pixels_per_cell), dtype=np.uint8))


def tag_mesh_path(tag_id: int) -> Path:
    return TAGS_DIR / f"tag36h11_{tag_id}.obj"


def write_tag_assets(tag_id: int, folder: Path = TAGS_DIR) -> Path:
    """Write tag36h11_<id>.png/.mtl/.obj into `folder`; returns the OBJ's path.

    The tile spans [-1/2, 1/2]^2 x [-TILE_THICKNESS, 0]; its top face carries
    the whole image, the other faces sample the white border.
    """
    folder.mkdir(parents=True, exist_ok=True)
    stem = f"tag36h11_{tag_id}"
    Image.fromarray(tag36h11_image(tag_id)).save(folder / f"{stem}.png", optimize=True)
    (folder / f"{stem}.mtl").write_text(
        f"newmtl tag\nKa 1 1 1\nKd 1 1 1\nKs 0 0 0\nmap_Kd {stem}.png\n")
    h, t = 0.5, TILE_THICKNESS
    corners = [(x, y, z) for z in (0.0, -t) for y in (-h, h) for x in (-h, h)]  # 1-based: top 1-4, bottom 5-8
    lines = [f"# tag36h11 id {tag_id}: written by groundplan.worlds.apriltag_textures", f"mtllib {stem}.mtl",
             *[f"v {x:g} {y:g} {z:g}" for x, y, z in corners],
             "vt 0 0", "vt 1 0", "vt 0 1", "vt 1 1", "vt 0.02 0.02",
             "vn 0 0 1", "vn 0 0 -1", "vn 0 -1 0", "vn 1 0 0", "vn 0 1 0", "vn -1 0 0", "usemtl tag",
             "f 1/1/1 2/2/1 4/4/1", "f 1/1/1 4/4/1 3/3/1"]
    white = [(2, (5, 7, 8, 6)), (3, (1, 5, 6, 2)), (4, (2, 6, 8, 4)), (5, (4, 8, 7, 3)), (6, (3, 7, 5, 1))]
    for normal, (a, b, c, d) in white:
        lines += [f"f {a}/5/{normal} {b}/5/{normal} {c}/5/{normal}", f"f {a}/5/{normal} {c}/5/{normal} {d}/5/{normal}"]
    path = folder / f"{stem}.obj"
    path.write_text("\n".join(lines) + "\n")
    return path


if __name__ == "__main__":
    for tag_id in range(len(TAG36H11_CODES)):
        print(write_tag_assets(tag_id))
