"""``bench parser``'s split and runs: disjoint sets of state pairs, the wall-time cap as a lower bound."""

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
    rows = run_bench(examples, 10, 5, horizons=(10,), cap_s=1e-6, settings=ParserSettings(epochs=2))
    assert [(r.learner, r.horizon) for r in rows] == [(FORMS, None), ("planning", 10)]
    assert all(r.capped for r in rows)  # each stops after its first command
    assert all(0.0 <= r.f1 <= 1.0 and r.learn_s > 0 for r in rows)
