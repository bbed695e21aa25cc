"""Joint-space paths (OMPL RRT-Connect under a validity callable) and their ruckig timing."""

import numpy as np
import pytest

from groundplan.planning.motion.joint_space import (JointLimits, JointPathFailure, plan_joint_path, shortcut,
                                                    time_joint_path)

LIMITS = JointLimits(velocity=(1.0, 0.5), acceleration=(2.0, 2.0), jerk=(10.0, 10.0))


def wall(q: np.ndarray) -> bool:
    """Free except a wall x in [-0.2, 0.2] for y < 0.6 (a path from left to right must go over it)."""
    return not (abs(q[0]) < 0.2 and q[1] < 0.6)


def test_a_path_goes_around_the_wall_and_every_edge_is_free():
    vertices = plan_joint_path([-1.0, 0.0], [1.0, 0.0], wall, [-1.5, -1.5], [1.5, 1.5], seed=3)
    assert np.allclose(vertices[0], [-1.0, 0.0]) and np.allclose(vertices[-1], [1.0, 0.0])
    assert max(v[1] for v in vertices) >= 0.6  # it climbed over the wall
    for a, b in zip(vertices[:-1], vertices[1:]):
        assert all(wall(a + (b - a) * s) for s in np.linspace(0, 1, 200))


def test_the_same_seed_gives_the_same_path():
    a = plan_joint_path([-1.0, 0.0], [1.0, 0.0], wall, [-1.5, -1.5], [1.5, 1.5], seed=5)
    b = plan_joint_path([-1.0, 0.0], [1.0, 0.0], wall, [-1.5, -1.5], [1.5, 1.5], seed=5)
    assert np.array_equal(a, b)


def test_a_free_straight_line_is_returned_without_search():
    assert plan_joint_path([0.5, 0.0], [1.0, 1.0], wall, [-1.5, -1.5], [1.5, 1.5]).shape == (2, 2)


def test_a_start_in_collision_is_refused_with_its_configuration():
    with pytest.raises(JointPathFailure, match="start configuration"):
        plan_joint_path([0.0, 0.0], [1.0, 0.0], wall, [-1.5, -1.5], [1.5, 1.5])


def test_shortcut_skips_vertices_a_free_edge_can_jump():
    zigzag = np.array([[0.5, 0.0], [0.6, 1.0], [0.7, 0.0], [0.8, 1.0]])
    assert np.array_equal(shortcut(zigzag, wall, 0.01), zigzag[[0, 3]])


def test_timing_ends_at_rest_on_the_goal_within_the_velocity_limits():
    trajectory = time_joint_path(np.array([[0.0, 0.0], [1.0, 0.2], [1.0, 1.0]]), LIMITS)
    times = np.linspace(0.0, trajectory.duration, 400)
    q = np.array([trajectory.sample(t) for t in times])
    velocity = np.abs(np.diff(q, axis=0)) / np.diff(times)[:, None]
    assert np.all(velocity.max(axis=0) <= np.array(LIMITS.velocity) * 1.02)
    assert np.allclose(trajectory.sample(trajectory.duration + 1.0), [1.0, 1.0])
    # phase-synchronised: the first edge is followed as a straight line in joint space
    first = q[times < trajectory.duration / 3]
    assert np.allclose(first[:, 1], 0.2 * first[:, 0], atol=1e-6)
