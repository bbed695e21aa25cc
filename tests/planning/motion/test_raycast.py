"""The numpy LIDAR against corridor walls: analytic ranges, misses, noise; walls of a union of boxes."""

import math

import numpy as np

from groundplan.planning.domains.corridor import Box, CorridorMap
from groundplan.planning.motion.raycast import ScanModel, clip_misses


def test_ranges_in_a_box_are_the_distances_to_its_walls():
    room = CorridorMap("room", (Box(-1.0, -2.0, 3.0, 2.0),))
    scan = ScanModel(fov_deg=270.0, rays=271, noise_std=0.0)
    ranges = scan.scan(room.segments, np.array([[0.0, 0.0, 0.0]]))[0]
    angles = scan.angles()
    ahead, left, right = ranges[np.argmin(abs(angles))], ranges[np.argmin(abs(angles - math.pi / 2))], \
        ranges[np.argmin(abs(angles + math.pi / 2))]
    assert math.isclose(ahead, 3.0) and math.isclose(left, 2.0) and math.isclose(right, 2.0)
    diagonal = ranges[np.argmin(abs(angles - math.pi / 4))]
    assert math.isclose(diagonal, 2.0 * math.sqrt(2.0), rel_tol=1e-9)


def test_misses_beyond_range_are_inf_and_clip_to_the_limit():
    corridor = CorridorMap("long", (Box(0.0, -0.5, 20.0, 0.5),))
    scan = ScanModel(noise_std=0.0)
    ranges = scan.scan(corridor.segments, np.array([[1.0, 0.0, 0.0]]))[0]
    assert np.isinf(ranges[len(ranges) // 2])
    assert clip_misses(ranges, 2.0).max() == 2.0


def test_noise_is_seeded():
    room = CorridorMap("room", (Box(-1.0, -1.0, 1.0, 1.0),))
    pose = np.array([[0.0, 0.0, 0.3]])
    a = ScanModel().scan(room.segments, pose, np.random.default_rng(4))
    b = ScanModel().scan(room.segments, pose, np.random.default_rng(4))
    truth = ScanModel().true_ranges(room.segments, pose)
    np.testing.assert_array_equal(a, b)
    assert 0.003 < np.std(a - truth) < 0.02


def test_touching_boxes_open_into_each_other():
    ell = CorridorMap("ell", (Box(0.0, 0.0, 4.0, 1.0), Box(3.0, 1.0, 4.0, 4.0)))
    scan = ScanModel(rays=3, fov_deg=180.0, noise_std=0.0)
    # from inside the first corridor looking up through the opening into the second
    up = scan.scan(ell.segments, np.array([[3.5, 0.5, 0.0]]))[0][2]
    assert math.isclose(up, 3.5)
    blocked = scan.scan(ell.segments, np.array([[1.0, 0.5, 0.0]]))[0][2]
    assert math.isclose(blocked, 0.5)
    assert not ell.is_free(2.0, 2.0) and ell.is_free(3.5, 3.0)


def test_the_drake_lidar_sees_what_the_ray_caster_casts():
    """The station's LIDAR (ray casting against the Drake wall slabs) and the numpy caster (against the wall
    segments the slabs are built from) agree to within the sensor's noise at the same pose."""
    from pydrake.systems.analysis import Simulator

    from groundplan.robots import load_scenario

    from groundplan.worlds.scenario import Start
    from groundplan.systems.station import build_station

    scenario = load_scenario("corridor-unseen-2")
    scenario = scenario.replace(start=Start(0.3, 2.1, 75.0))
    station = build_station(scenario)
    context = station.create_context(None)
    Simulator(station.diagram, context).AdvanceTo(0.02)
    drake = station.diagram.GetOutputPort("ranges").Eval(context)
    model = ScanModel()
    numpy_ranges = model.true_ranges(scenario.world_data.corridor_map.segments,
                                     np.array([[0.3, 2.1, math.radians(75.0)]]))[0]
    seen = np.isfinite(drake) & np.isfinite(numpy_ranges)
    assert seen.mean() > 0.9
    assert np.array_equal(np.isfinite(drake), np.isfinite(numpy_ranges))
    assert np.abs(drake[seen] - numpy_ranges[seen]).max() < 0.06
