"""``groundplan eval seq2seq --model F``: one trained translator (lifted or not) on every command of a corpus.

Exact match and equivalence under both decodings, accuracy by formula shape,
the time to translate one command on its own (as ``ground`` does), the
corpus's ceiling and the error report :func:`print_errors` prints for
cross-validation too.
"""

from __future__ import annotations

import time
from pathlib import Path
from typing import Optional

from rich import box
from rich.markup import escape
from rich.table import Table

from ..console import console, fail as _fail
from ..provenance import write_json
from .lifted import print_shapes, read_in_domain
from .options import set_torch_threads


def eval_model(path: Path, corpus: Path, commands, formulas, decoding: str, json_path: Optional[Path],
                domain: Optional[str] = None) -> None:
    """``eval seq2seq --model``: one trained translator on every command of a corpus, both decodings, and
    the time to translate one command; a lifted one fills in ``domain``'s propositions."""
    import numpy as np

    from ..grounding.error_analysis import unreachable
    from ..grounding.lifting import accuracy_by_shape
    from ..grounding.model_file import ModelFileError
    from ..grounding.seq2seq.canonical import equivalent
    from ..grounding.seq2seq.errors import error_report
    from ..grounding.seq2seq.evaluation import DECODINGS, is_valid_formula
    from ..grounding.seq2seq.grammar import OPERATOR_ARITY
    from ..grounding.seq2seq.lifted import LiftedTranslator, load_any_translator

    try:
        translator = load_any_translator(path)
    except ModelFileError as err:
        _fail(str(err), code=2)
    if domain is not None:
        translator = read_in_domain(translator, domain, path)
    set_torch_threads(1)
    unknown = sorted({t for f in formulas for t in f.split()} - set(translator.propositions) - set(OPERATOR_ARITY))
    if unknown:
        console.print(f"[yellow]warning[/yellow]: the model never saw {', '.join(unknown)}: those commands "
                      "cannot be right", soft_wrap=True)
    table = Table(title=f"exact match of {path} on all {len(commands)} commands of {corpus}", title_justify="left",
                  box=box.SIMPLE_HEAD)
    for name, justify in (("decoding", "left"), ("exact match", "right"), ("equivalent", "right"),
                          ("invalid", "right")):
        table.add_column(name, justify=justify)
    summaries, reports, shapes = {}, {}, {}
    for d in DECODINGS:
        predictions = translator.translate(commands, constrained=d == "constrained")
        shapes[d] = accuracy_by_shape(formulas, predictions)
        accuracy = sum(p == f for p, f in zip(predictions, formulas)) / len(formulas)
        same = sum(equivalent(f, p, translator.declared) for p, f in zip(predictions, formulas)) / len(formulas)
        invalid = sum(not is_valid_formula(p, translator.declared) for p in predictions) / len(formulas)
        summaries[d] = {"accuracy": accuracy, "equivalent": same, "invalid_rate": invalid}
        reports[d] = error_report(commands, formulas, predictions, declared=translator.declared)
        table.add_row(d, f"{100 * accuracy:.2f}%", f"{100 * same:.2f}%", f"{100 * invalid:.2f}%")
    console.print(table)
    latency = _single_command_ms(translator, commands)
    console.print(f"one command at a time (first {len(latency)}, one thread): median "
                  f"{np.median(latency):.1f} ms, p95 {np.percentile(latency, 95):.1f} ms")
    total, _, lost = unreachable(commands, formulas)
    console.print(f"ceiling: {100 * (1 - lost / total):.2f}% ({lost} commands no text-only model can get right)")
    print_errors(reports[decoding], decoding)
    print_shapes(shapes[decoding])
    if json_path is not None:
        write_json(json_path, {"corpus": str(corpus), "model": str(path), "commands": len(commands),
                               "decoding": decoding, **summaries[decoding], "decodings": summaries,
                               "unknown_target_tokens": unknown, "shapes": shapes,
                               "lifted": isinstance(translator, LiftedTranslator),
                               "domain": getattr(translator, "domain", None),
                               "single_command_ms": {"median": float(np.median(latency)),
                                                     "p95": float(np.percentile(latency, 95)),
                                                     "commands": len(latency)},
                               "errors": {d: r.to_dict() for d, r in reports.items()}}, seeds={}, indent=1)
        console.print(f"json: {json_path}")


LATENCY_COMMANDS = 200


def _single_command_ms(translator, commands) -> list[float]:
    """Wall milliseconds to translate each of the first :data:`LATENCY_COMMANDS` commands on its own
    (constrained decoding), as ``ground`` does, after one untimed warm-up."""
    translator.translate(commands[:1])
    times = []
    for command in commands[:LATENCY_COMMANDS]:
        start = time.perf_counter()
        translator.translate([command])
        times.append(1000.0 * (time.perf_counter() - start))
    return times


def print_errors(report, decoding: str) -> None:
    console.print(f"[bold]errors ({decoding} decoding)[/bold]: {report.total - report.correct} of {report.total}: " +
                  ", ".join(f"{k} {v}" for k, v in report.by_class.items()))
    for kind, examples in report.examples.items():
        for command, reference, prediction in examples[:2]:
            console.print(f"  {kind}: {escape(command)!s} -> {escape(prediction)} (reference {escape(reference)})",
                          soft_wrap=True)
    for title, rows in (("command words", report.by_command_length), ("formula tokens", report.by_formula_length)):
        console.print(f"  accuracy by {title}: " +
                      ", ".join(f"{r.label}: {100 * r.accuracy:.1f}% (n={r.count})" for r in rows), soft_wrap=True)
    table = Table(title="most common errors", title_justify="left", box=box.SIMPLE_HEAD)
    for name, justify in (("reference", "left"), ("prediction", "left"), ("n", "right"), ("", "left"),
                          ("lost", "left"), ("gained", "left"), ("n", "right")):
        table.add_column(name, justify=justify)
    for i in range(max(len(report.confusions), len(report.substitutions))):
        left = report.confusions[i] if i < len(report.confusions) else ("", "", "")
        right = report.substitutions[i] if i < len(report.substitutions) else ("", "", "")
        table.add_row(*(escape(str(v)) for v in left), "", *(escape(str(v)) for v in right))
    if report.confusions:
        console.print(table)
