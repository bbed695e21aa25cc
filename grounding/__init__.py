"""Natural-language grounding: corpora, lifted goals, IBM2, classifiers, seq2seq, semantic parser, evaluation."""
