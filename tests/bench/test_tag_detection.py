"""The detection accuracy measurement: seeded placements scored against the true block poses."""

import pytest

from groundplan.bench.tag_detection import accuracy_table, measure_detection_accuracy, scan_pose
from groundplan.worlds.kinds import load_world

WORLD = load_world("baxter-table")


def test_a_few_placements_are_scored_and_reproducible():
    first = measure_detection_accuracy(WORLD, placements=4, seed=2, hidden_tag_rate=1.0)
    assert first.fused.blocks == first.tags.blocks >= 4 and first.fused.id_accuracy == 1.0
    assert first.fused.position_error_mm[1] < 3.0 and first.fused.yaw_error_deg[1] < 5.0
    assert first.hidden_found == first.hidden_placed == 4 and first.hidden_colour_wrong == 0
    assert first.hidden_colour_correct >= 3
    assert first.false_blocks == 0 and first.found_without_tag == 0
    again = measure_detection_accuracy(WORLD, placements=4, seed=2, hidden_tag_rate=1.0)
    assert again.fused.position_errors_mm == first.fused.position_errors_mm
    assert "fused with depth" in str(accuracy_table(first).columns[0]._cells)


def test_the_scan_pose_looks_down_on_the_reveal_area_from_the_given_height():
    X_WC = scan_pose(WORLD, 0.35)
    assert X_WC.translation() == pytest.approx([WORLD.reveal.x, WORLD.reveal.y, WORLD.table.z + 0.35])
    assert X_WC.rotation().matrix()[:, 2] == pytest.approx([0.0, 0.0, -1.0])


@pytest.mark.slow
def test_the_issue_targets_over_100_seeded_placements():
    result = measure_detection_accuracy(WORLD, placements=100, seed=0)
    assert result.fused.id_accuracy >= 0.99
    assert result.fused.position_error_mm[0] <= 3.0 and result.fused.yaw_error_deg[0] <= 5.0
    assert result.hidden_colour_wrong == 0 and result.false_blocks == 0
