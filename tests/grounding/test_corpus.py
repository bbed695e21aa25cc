"""Parallel corpus loading and reward-function label validation: formats and errors naming file and line."""

from __future__ import annotations

from pathlib import Path

import pytest

from groundplan.grounding.corpus import (BLANK_LABEL, BOM, CRLF, TRAILING_BLANK, UNDECODABLE, CorpusError,
                                        blemish_counts, corpus_warnings, find_parallel_files, load_parallel)
from groundplan.grounding.dataset import load_multilevel_corpus
from groundplan.grounding.reward_functions import LabelError, across_levels, parse_reward_function


def test_en_ml_directory_groups_in_order(tiny_cleanup_corpus):
    examples = load_parallel(tiny_cleanup_corpus)
    assert [g.group for g in find_parallel_files(tiny_cleanup_corpus)] == ["L0", "L1", "L2"]
    assert examples[0].text == "go up one step" and examples[0].label == "goNorth"
    assert examples[0].line == 1 and examples[0].where.endswith("L0.ml:1")
    assert len(examples) == 15 + 9 + 9


def test_src_tar_layout_and_prefix_with_ltl_labels(tmp_path):
    (tmp_path / "train_src.txt").write_text("go to the blue room then the red one\n  avoid   red \n")
    (tmp_path / "train_tar.txt").write_text("F & B F R\nG ! R\n")
    for where in (tmp_path, tmp_path / "train", tmp_path / "train_src.txt"):
        examples = load_parallel(where)
        assert [(e.text, e.label, e.group) for e in examples] == [
            ("go to the blue room then the red one", "F & B F R", "train"), ("avoid red", "G ! R", "train")]


def test_mismatched_line_counts_name_both_files(tmp_path):
    (tmp_path / "L0.en").write_text("a\nb\nc\n")
    (tmp_path / "L0.ml").write_text("goNorth\ngoSouth\n")
    with pytest.raises(CorpusError, match=r"L0.en has 3 lines but .*L0.ml has 2.*after line 2"):
        load_parallel(tmp_path)


def test_blemishes_are_warned_with_file_and_line_and_counted(tmp_path):
    (tmp_path / "L0.en").write_bytes(b"a\r\nb\r\nc caf\xe9\r\nd\r\n")
    (tmp_path / "L0.ml").write_bytes(b"\xef\xbb\xbfgoNorth\r\n   \r\ngoSouth\r\ngoEast\r\n\r\n\r\n")
    with corpus_warnings() as found:
        examples = load_parallel(tmp_path)
    assert [(e.text, e.label, e.line) for e in examples] == [
        ("a", "goNorth", 1), ("c caf\ufffd", "goSouth", 3), ("d", "goEast", 4)]
    counts = blemish_counts(found)
    assert counts == {CRLF: 2, BLANK_LABEL: 1, UNDECODABLE: 1, BOM: 1, TRAILING_BLANK: 1}
    messages = " ".join(str(w) for w in found)
    assert "L0.ml:2: blank label, command 'b' skipped" in messages and "L0.en:3: not UTF-8" in messages


def test_blank_lines_only_at_the_end_of_one_file_differ_still_structural_otherwise(tmp_path):
    (tmp_path / "L0.en").write_text("a\nb\n\n")
    (tmp_path / "L0.ml").write_text("goNorth\ngoSouth\n")
    with corpus_warnings() as found:
        assert len(load_parallel(tmp_path)) == 2
    assert blemish_counts(found) == {TRAILING_BLANK: 1}
    (tmp_path / "L0.en").write_text("a\nb\nc\n")
    with pytest.raises(CorpusError, match="has 3 lines but"):
        load_parallel(tmp_path)


def test_missing_partner_and_empty_folder(tmp_path):
    with pytest.raises(CorpusError, match="holds no parallel corpus files"):
        load_parallel(tmp_path)
    (tmp_path / "L0.en").write_text("a\n")
    with pytest.raises(CorpusError, match="no label file beside it: expected L0.ml"):
        load_parallel(tmp_path)
    with pytest.raises(CorpusError, match="neither a corpus directory nor a prefix"):
        load_parallel(tmp_path / "nothing")


def test_empty_command_is_kept(tmp_path):
    (tmp_path / "L0.en").write_text("\n")
    (tmp_path / "L0.ml").write_text("goNorth\n")
    assert load_parallel(tmp_path)[0].text == ""


def test_unknown_reward_function_names_file_and_line(tiny_cleanup_corpus):
    ml = tiny_cleanup_corpus / "L2.ml"
    lines = ml.read_text().splitlines()
    lines[4] = "agentInRegion agent0 room7"
    ml.write_text("\n".join(lines) + "\n")
    with pytest.raises(LabelError, match=r"L2.ml:5: unknown reward function 'agentInRegion agent0 room7' at level 2"):
        load_multilevel_corpus(tiny_cleanup_corpus)
    lines[4] = "flyTo moon"
    ml.write_text("\n".join(lines) + "\n")
    with pytest.raises(LabelError, match=r"L2.ml:5: 'flyTo' is not a reward function name"):
        load_multilevel_corpus(tiny_cleanup_corpus)


def test_reward_function_grammar_and_levels():
    rf = parse_reward_function("agentInRegion agent0 room1 blockInRegion block0 room2")
    assert [str(a) for a in rf.atoms] == ["agentInRegion agent0 room1", "blockInRegion block0 room2"]
    with pytest.raises(ValueError, match="takes 2 arguments"):
        parse_reward_function("agentInRoom agent0")
    assert across_levels("agentInRoom agent0 room1 blockInRoom block0 room2", 2) == \
        "agentInRegion agent0 room1 blockInRegion block0 room2"
    assert across_levels("agentInRegion agent0 room1", 0) == "agentInRoom agent0 room1"


def test_the_shipped_corpus_loads_from_the_package():
    import groundplan
    from groundplan.datasets import RSS2017_CORPUS

    assert RSS2017_CORPUS.is_relative_to(Path(groundplan.__file__).parent)
    assert (RSS2017_CORPUS / "README.md").is_file() and (RSS2017_CORPUS.parent / "README.md").is_file()
    examples = load_multilevel_corpus(RSS2017_CORPUS).examples
    assert len(examples) == 1309 + 872 + 866
    assert {e.level for e in examples} == {0, 1, 2}


def test_one_pass_gives_lifted_examples_with_their_line_and_the_label_space(tiny_cleanup_corpus):
    corpus = load_multilevel_corpus(tiny_cleanup_corpus)
    first = corpus.examples[0]
    assert (first.text, first.level, first.lifted) == ("go up one step", 0, "goNorth")
    assert first.where.endswith("L0.ml:1")
    chair = next(e for e in corpus.examples if e.level == 2 and "chair" in e.text)
    assert chair.lifted == "blockInRegion blockIsChair roomIsBlue"
    assert (2, chair.lifted) in corpus.labels and len(corpus.labels) == 5 + 3 + 3


def test_an_object_the_world_lacks_names_file_and_line(tiny_cleanup_corpus):
    from groundplan.planning.domains.cleanup_binding import BindingError

    (tiny_cleanup_corpus / "L2.commands").unlink()
    ml = tiny_cleanup_corpus / "L2.ml"
    lines = ml.read_text().splitlines()
    lines[1] = "agentInRegion agent0 room9"
    ml.write_text("\n".join(lines) + "\n")
    with pytest.raises(BindingError, match=r"L2.ml:2: .*no object 'room9'"):
        load_multilevel_corpus(tiny_cleanup_corpus)
