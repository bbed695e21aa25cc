"""The hand-written corridor commands: well formed, at least 60 a robot, every behaviour of the robot said."""

from pathlib import Path

import pytest

import groundplan
from groundplan.robots import robot_module

FOLDER = Path(groundplan.__file__).resolve().parent / "datasets" / "corridor-commands"


@pytest.mark.parametrize("robot", ["turtlebot", "movo"])
def test_each_robot_has_sixty_commands_over_all_its_behaviours(robot):
    rows = [line.split("\t") for line in (FOLDER / f"{robot}.tsv").read_text().splitlines()]
    assert all(len(row) == 2 and row[0].strip() for row in rows)
    behaviours = robot_module(robot).symbol_profile.behaviours
    assert len(rows) >= 60 and {b for _, b in rows} == set(behaviours)
    assert len({c for c, _ in rows}) == len(rows), "no command twice"


@pytest.mark.parametrize("robot", ["turtlebot", "movo"])
def test_the_development_commands_cover_every_behaviour_and_share_none_with_the_test_set(robot):
    rows = [line.split("\t") for line in (FOLDER / "dev" / f"{robot}.tsv").read_text().splitlines()]
    test = {line.split("\t")[0] for line in (FOLDER / f"{robot}.tsv").read_text().splitlines()}
    assert all(len(row) == 2 and row[0].strip() for row in rows)
    assert {b for _, b in rows} == set(robot_module(robot).symbol_profile.behaviours)
    assert len({c for c, _ in rows}) == len(rows) and not {c for c, _ in rows} & test
