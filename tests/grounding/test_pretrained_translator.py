"""``--arch pretrained``: MiniLM fine-tuned under the Transformer decoder with copy attention."""

import torch

from groundplan.grounding.finetuned import load_transformer
from groundplan.grounding.seq2seq.training import TrainingConfig
from groundplan.grounding.seq2seq.translator import LtlTranslator, load_translator, save_translator

PRETRAINED = dict(attention="copy", encoder="minilm-ft", decoder="transformer", hidden_size=64)
PLACES = ("kitchen", "office", "garage", "library")


def landmark_pairs(avoided=PLACES):
    """Commands naming landmarks whose propositions are their own names: "go to the kitchen" is ``F kitchen``."""
    commands, formulas = [], []
    for place in PLACES:
        commands += [f"go to the {place}", f"please head to the {place}"]
        formulas += [f"F {place}", f"F {place}"]
        if place in avoided:
            commands.append(f"stay out of the {place}")
            formulas.append(f"G ! {place}")
    return commands, formulas


def test_a_word_that_names_a_proposition_copies_to_it_whatever_its_case():
    commands, formulas = landmark_pairs()
    translator = LtlTranslator.fit(commands, formulas, training=TrainingConfig(epochs=1, batch_size=8), **PRETRAINED)
    pieces, copies = translator.source_ids(["Go to the KITCHEN now"])[0]
    target = translator.target_vocabulary
    assert len(pieces) == len(copies) == 7  # MiniLM's pieces: [CLS] go to the kitchen now [SEP]
    assert copies == [0, 0, 0, 0, target.index("kitchen"), 0, 0]
    assert translator.source_ids(["go to the red room"])[0][1] == [0] * 7


def test_copy_attention_reads_a_landmark_in_a_phrasing_it_was_never_trained_with(tmp_path):
    commands, formulas = landmark_pairs(avoided=PLACES[:3])  # "stay out of the library" is never seen
    translator = LtlTranslator.fit(commands, formulas, training=TrainingConfig(epochs=30, batch_size=4, seed=1),
                                   frozen_layers=4, **PRETRAINED)
    assert translator.translate(commands) == formulas
    assert translator.translate(["stay out of the library"]) == ["G ! library"]
    before = load_transformer().state_dict()
    after = translator.model.encoder.transformer.state_dict()
    for frozen in ("embeddings.word_embeddings.weight", "encoder.layer.3.output.dense.weight"):
        assert torch.equal(before[frozen], after[frozen])
    assert not torch.equal(before["encoder.layer.5.output.dense.weight"], after["encoder.layer.5.output.dense.weight"])
    loaded = load_translator(save_translator(translator, tmp_path / "pretrained.pt"))
    assert loaded.to_payload()["architecture"] == "pretrained"
    assert loaded.translate_scored(commands[:4]) == translator.translate_scored(commands[:4])
