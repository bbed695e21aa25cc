"""``bench parser``'s split and runs: disjoint sets of state pairs, the wall-time cap as a lower bound, the runs on
the sweep runner."""

from __future__ import annotations

from groundplan.grounding.parser.bench import FORMS, draw_split, run_bench
from groundplan.grounding.parser.corpus import load_corpus
from groundplan.grounding.parser.model import ParserSettings


def test_the_split_shares_no_set_of_state_pairs(corpus_slice):
    examples = load_corpus(corpus_slice)
    train, test = draw_split(examples, 20, 8, seed=3)
    assert len(train) == 20 and len(test) == 8
    assert not {examples[i].pair_key for i in train} & {examples[i].pair_key for i in test}


def test_a_run_cut_by_the_cap_is_marked(corpus_slice):
    examples = load_corpus(corpus_slice)
    result = run_bench(examples, 10, 5, horizons=(10,), cap_s=1e-6, settings=ParserSettings(epochs=2))
    rows = result.rows
    assert not result.interrupted
    assert [(r.learner, r.horizon) for r in rows] == [(FORMS, None), ("planning", 10)]
    assert all(r.capped for r in rows)  # each stops after its first command
    assert all(0.0 <= r.f1 <= 1.0 and r.learn_s > 0 for r in rows)


def test_one_and_two_workers_give_the_same_rows_in_run_order(corpus_slice):
    examples = load_corpus(corpus_slice)
    runs = [run_bench(examples, 20, 8, horizons=(10, 1), settings=ParserSettings(epochs=3), workers=workers)
            for workers in (1, 2)]
    one, two = ([{k: v for k, v in r.to_dict().items() if k != "learn_s"} for r in run.rows] for run in runs)
    assert [r["horizon"] for r in two] == [None, 10, 1] and not runs[1].interrupted
    assert one == two
    assert any(r["f1"] > 0 for r in one), "every F1 is 0: the comparison says little"
