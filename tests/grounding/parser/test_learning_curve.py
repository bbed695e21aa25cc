"""The learning curve: training shares nested, grouped and seeded; share 1 is the plain cross-validation; the CLI."""

from __future__ import annotations

import json
import math

import pytest
from typer.testing import CliRunner

from groundplan.cli import app
from groundplan.grounding.parser import learning_curve as curve_module
from groundplan.grounding.parser.corpus import grouped_folds, load_corpus
from groundplan.grounding.parser.evaluation import Scores, fold_jobs, training_groups
from groundplan.grounding.parser.learning_curve import PUBLISHED_COMMANDS, learning_curve

runner = CliRunner()
SHARES = (0.25, 0.5, 0.75, 1.0)


def invoke(*args: str):
    return runner.invoke(app, list(args), env={"COLUMNS": "200", "NO_COLOR": "1"})


@pytest.fixture(scope="module")
def examples(corpus_slice):
    return load_corpus(corpus_slice)


def texts_and_keys(job):
    return [(e.text, e.pair_key) for e in job.train]


def test_smaller_shares_train_on_a_subset_of_whole_pair_sets(examples):
    per_share = {share: fold_jobs(examples, 3, seed=4, train_share=share) for share in SHARES}
    for fold in range(3):
        test_texts = {tuple(e.text for e in per_share[share][fold].test) for share in SHARES}
        assert len(test_texts) == 1  # the test fold does not depend on the share
        everything = per_share[1.0][fold].train
        previous: set = set()
        for share in SHARES:
            kept = set(texts_and_keys(per_share[share][fold]))
            assert previous <= kept
            previous = kept
            keys = {key for _, key in kept}
            assert len(keys) == max(1, round(share * len({e.pair_key for e in everything})))
            # a pair set is kept whole: every training command of a kept set is there
            assert kept == {(e.text, e.pair_key) for e in everything if e.pair_key in keys}
    assert len(per_share[0.25][0].train) < len(per_share[1.0][0].train)


def test_the_subsample_is_seeded(examples):
    indices = list(range(len(examples)))
    assert training_groups(examples, indices, 0.5, 7, 0) == training_groups(examples, indices, 0.5, 7, 0)
    draws = {tuple(training_groups(examples, indices, 0.5, seed, fold)) for seed in (0, 1, 2) for fold in (0, 1)}
    assert len(draws) > 1


def test_share_one_trains_on_the_whole_complement_of_each_fold_in_file_order(examples):
    for job, test_idx in zip(fold_jobs(examples, 3, seed=2, train_share=1.0), grouped_folds(examples, 3, 2)):
        held = set(test_idx)
        assert [e.text for e in job.train] == [e.text for i, e in enumerate(examples) if i not in held]


@pytest.mark.parametrize("share", [0.0, -0.5, 1.5])
def test_a_share_outside_zero_to_one_is_refused(examples, share):
    with pytest.raises(ValueError, match="share"):
        fold_jobs(examples, 2, train_share=share)


def test_ctrl_c_keeps_only_the_shares_whose_folds_all_finished(examples, monkeypatch):
    def stopped_after_three(function, jobs, workers, backend, address, on_result):
        return {i: (Scores(total=len(jobs[i].test)), 0.0, 0) for i in range(3)}, True

    monkeypatch.setattr(curve_module, "collect_sweep", stopped_after_three)
    result = learning_curve(examples, 2, [0.5, 1.0])
    assert result.interrupted and [p.share for p in result.points] == [0.5]


def test_the_curve_json_and_plot_and_share_one_matches_plain_folds(corpus_slice, tmp_path):
    plain, curved, plot = tmp_path / "plain.json", tmp_path / "curve.json", tmp_path / "figs" / "curve.png"
    result = invoke("eval", "parser", "--corpus", str(corpus_slice), "--folds", "2", "--epochs", "2",
                    "--json", str(plain))
    assert result.exit_code == 0, result.output
    result = invoke("eval", "parser", "--corpus", str(corpus_slice), "--folds", "2", "--epochs", "2",
                    "--curve", "1,0.5", "--workers", "2", "--plot", str(plot), "--json", str(curved))
    assert result.exit_code == 0, result.output
    assert "extrapolat" in result.output and f"{PUBLISHED_COMMANDS:,}" in result.output
    data, reference = json.loads(curved.read_text()), json.loads(plain.read_text())
    rows = data["curve"]
    assert [r["share"] for r in rows] == [0.5, 1.0] and not data["interrupted"]
    assert rows[0]["train_commands_mean"] < rows[1]["train_commands_mean"]
    assert {"precision", "recall", "f1", "failures", "folds"} <= set(rows[0]) and len(rows[0]["folds"]) == 2
    for key in ("precision", "recall", "f1", "failures"):
        assert rows[1][key] == reference[key]
    fit = data["curve_fit"]
    assert fit["extrapolated_commands"] == PUBLISHED_COMMANDS
    assert fit["extrapolated_f1"] == pytest.approx(fit["slope"] * math.log(PUBLISHED_COMMANDS) + fit["intercept"])
    assert plot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.parametrize("shares, token", [("0.5,abc", "'abc'"), ("0,1", "'0'"), ("0.5,1.5", "'1.5'"),
                                           ("0.5,,1", "''")])
def test_a_bad_curve_token_exits_2_naming_it(corpus_slice, shares, token):
    result = invoke("eval", "parser", "--corpus", str(corpus_slice), "--folds", "2", "--curve", shares)
    assert result.exit_code == 2
    assert f"{token} is not a share" in result.output


def test_curve_needs_folds_and_plot_needs_curve(corpus_slice, tmp_path):
    result = invoke("eval", "parser", "--corpus", str(corpus_slice), "--curve", "0.5,1")
    assert result.exit_code == 2 and "--curve needs --folds" in result.output
    result = invoke("eval", "parser", "--corpus", str(corpus_slice), "--folds", "2", "--plot", str(tmp_path / "c.png"))
    assert result.exit_code == 2 and "--plot needs --curve" in result.output
