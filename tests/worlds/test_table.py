"""The table-top world: the embedded one loads; bad files fail naming the file and the key; free spots keep apart."""

import math

import numpy as np
import pytest

from groundplan.worlds.kinds import load_world
from groundplan.worlds.table import sample_free_spot
from groundplan.worlds.files import WORLDS
from groundplan.worlds.schema import ScenarioError

TEXT = (WORLDS / "baxter-table.yaml").read_text()
WORLD = load_world("baxter-table")
OFF_TABLE = f"{{x: {WORLD.table.x + WORLD.table.length}, y: {WORLD.table.y}, length: 0.1, width: 0.1}}"
ON_BIN = f"{{x: {WORLD.bin.x}, y: {WORLD.bin.y}, length: 0.1, width: 0.1}}"


def _load(tmp_path, text: str):
    path = tmp_path / "table.yaml"
    path.write_text(text)
    return load_world(path)


def test_embedded_world_has_four_colours_and_a_tag_per_block():
    world = WORLD
    assert set(world.colours) == {"red", "green", "blue", "yellow"}
    assert world.tag_ids == tuple(range(16)) and world.tag_colours[0] == "red" and world.tag_colours[15] == "yellow"
    assert world.camera.width == 640 and world.camera.mode == "image"


def _replace_line(key: str, line: str) -> str:
    """The embedded world's text with its line starting ``key`` replaced by ``line``."""
    lines = TEXT.splitlines()
    (index,) = [i for i, text in enumerate(lines) if text.lstrip().startswith(key)]
    lines[index] = line
    return "\n".join(lines) + "\n"


@pytest.mark.parametrize("key, line, message", [
    ("aside:", f"aside: {OFF_TABLE}", r"table.yaml: aside: .* not inside the table"),
    ("reveal:", f"reveal: {ON_BIN}", r"table.yaml: bin and reveal overlap"),
    ("yellow: [12", "  yellow: [12, 13, 14, 3]", r"table.yaml: tags: yellow: id 3 is given twice"),
    ("yellow: [12", "  purple: [12]", r"table.yaml: tags: 'purple' is not one of the colours"),
    ("yellow: [12", "  yellow: [12, 99]", r"table.yaml: tags: yellow: tag36h11 id 99 has no texture"),
    ("block_size:", "block_size: -0.04", r"table.yaml: block_size: -0.04 m is outside"),
    ("red: [0.", "  red: [0.85, 0.15]", r"table.yaml: colours: red: needs three values"),
    ("camera:", "camera: {lens: wide, width: 640}", r"table.yaml: .*lens"),
    ("camera:", "camera: {mode: rendered}", r"table.yaml: camera: mode must be 'image' or 'geometric'"),
    ("block_contact:", "block_contact: soft", r"table.yaml: block_contact must be one of hydroelastic, corners"),
])
def test_bad_world_files_name_the_file_and_the_key(tmp_path, key, line, message):
    with pytest.raises(ScenarioError, match=message):
        _load(tmp_path, _replace_line(key, line))


def test_an_unknown_world_name_lists_the_known_ones():
    with pytest.raises(ScenarioError, match="baxter-table"):
        load_world("no-such-table")


def test_free_spots_stay_in_the_area_and_apart():
    world = WORLD
    rng = np.random.default_rng(3)
    spots = []
    for _ in range(5):
        spot = sample_free_spot(world.reveal, rng, spots, world.block_size)
        assert spot is not None and world.reveal.contains(*spot, margin=world.block_size / math.sqrt(2) - 1e-9)
        spots.append(spot)
    gaps = [math.dist(a, b) for i, a in enumerate(spots) for b in spots[i + 1:]]
    assert min(gaps) >= world.block_size * math.sqrt(2) + 0.01 - 1e-9
    xmin, ymin, xmax, ymax = world.reveal.bounds
    crowded = [(x, y) for x in np.linspace(xmin, xmax, 7) for y in np.linspace(ymin, ymax, 7)]
    assert sample_free_spot(world.reveal, rng, crowded, world.block_size) is None
