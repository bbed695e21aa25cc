"""The planner process: plans run in a child process, failures come back as exceptions, scripts need no guard."""

import pickle
import subprocess
import sys
import textwrap

import pytest

from groundplan.planning.plan_process import PlanProcess


def test_results_and_exceptions_come_back_in_order():
    process = PlanProcess()
    squares = [process.submit(pow, n, 2) for n in range(5)]
    failing = process.submit(int, "not a number")
    assert [f.result(timeout=60) for f in squares] == [0, 1, 4, 9, 16]
    with pytest.raises(ValueError, match="not a number"):
        failing.result(timeout=60)


def test_an_unguarded_script_can_plan_off_the_tick(tmp_path):
    script = tmp_path / "script.py"
    script.write_text(textwrap.dedent("""
        from groundplan.planning.deferred import plan_worker
        print(plan_worker().submit_to_process(sum, [1, 2, 3]).result(timeout=60))
    """))
    done = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == "6"


def test_a_request_that_cannot_be_pickled_fails_its_future_and_the_next_still_runs():
    process = PlanProcess()
    bad = process.submit(pow, lambda: 0, 2)
    good = process.submit(pow, 3, 2)
    with pytest.raises((pickle.PicklingError, AttributeError, TypeError)):
        bad.result(timeout=60)
    assert good.result(timeout=60) == 9
