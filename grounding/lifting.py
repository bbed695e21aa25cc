"""Lifted commands and formulas: referring expressions to placeholders and back (Lang2LTL, Liu et al. CoRL 2023).

Lang2LTL translates a command whose referring expressions were replaced by
placeholders into a formula over placeholder propositions, then grounds each
placeholder to a proposition of the environment, so one translator serves
environments whose propositions it never saw. Here a span (:mod:`.ltl_spans`)
of kind ``room`` or ``colour`` names a colour; it lifts to ``ref1``,
``ref2``, ... numbered by distinct colour in order of first appearance (a
colour said twice is one placeholder). An ``object`` span is replaced by its
value (``the seat`` -> ``chair``), so the translator reads one word for it.

A domain's colour propositions carry a role beside the colour
(:data:`COLOUR_ROLES`, aligned with the domain's
:data:`.ltl_corpus_gen.COLOUR_PROPOSITIONS`): the bare placeholder ``refK``
stands for the proposition a domain makes true of a colour by reaching it or
handling it (Cleanup: the robot in that room, ``R``; pick-and-place: a block
of that colour just put in the bin, ``binned_red``); any other role is the
role's name before it (``chair_in_ref1`` for ``chair_in_blue``, ``N_ref1``
for ``N_red``). A proposition whose colour no span names stays as it is
(real commands often leave the room unsaid). :func:`fill_formula` maps the
placeholders back through the naming of whichever domain reads the command;
a placeholder with no referent or a role that domain lacks cannot be filled
(:class:`FillError`).
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Mapping, Sequence

from ..planning.domains import cleanup_4room, pick_place
from .ltl_corpus_gen import COLOUR_PROPOSITIONS
from .ltl_spans import Span

COLOUR_KINDS = ("room", "colour")
"""Span kinds whose value is a colour, lifted to placeholders; ``object`` spans are replaced by their value."""
PLACEHOLDER = "ref{}"
REFERENT = ""
"""The role of a colour's own proposition (reached or handled), written as the bare placeholder."""
COLOUR_ROLES: Mapping[str, tuple[str, ...]] = {
    cleanup_4room.NAME: (REFERENT, "chair_in"),
    pick_place.NAME: ("N", REFERENT),
}
"""Per domain, the role of each colour proposition, in the order of :data:`.ltl_corpus_gen.COLOUR_PROPOSITIONS`."""
_LIFTED = re.compile(r"(?:(?P<role>[A-Za-z_][A-Za-z0-9_]*?)_)?ref(?P<index>[1-9][0-9]*)\Z")


class FillError(ValueError):
    """A lifted formula the reading domain cannot fill; the message names the token."""


@dataclass(frozen=True)
class DomainNaming:
    """A domain's colour propositions by (colour, role), and the other way round."""

    domain: str
    propositions: Mapping[tuple[str, str], str]
    roles: Mapping[str, tuple[str, str]]

    @classmethod
    def of(cls, domain: str) -> "DomainNaming":
        if domain not in COLOUR_ROLES:
            raise ValueError(f"no lifting for domain {domain!r}; domains: {', '.join(COLOUR_ROLES)}")
        roles = COLOUR_ROLES[domain]
        table = {}
        for colour, names in COLOUR_PROPOSITIONS[domain].items():
            if len(names) != len(roles):
                raise ValueError(f"{domain}: {colour} has {len(names)} propositions but {len(roles)} roles")
            table.update({(colour, role): name for role, name in zip(roles, names)})
        return cls(domain, table, {name: key for key, name in table.items()})

    @property
    def colours(self) -> tuple[str, ...]:
        return tuple(dict.fromkeys(colour for colour, _ in self.propositions))

    def role_of(self, proposition: str) -> tuple[str, str] | None:
        """(colour, role) of a colour proposition, None for any other token."""
        return self.roles.get(proposition)


def domain_of(formulas: Sequence[str]) -> str:
    """The domain whose colour propositions the formulas use (the first with most of them); ValueError if none."""
    used = {t for f in formulas for t in f.split()}
    counts = {d: len(used & set(DomainNaming.of(d).propositions.values())) for d in COLOUR_ROLES}
    best = max(counts, key=counts.get)
    if not counts[best]:
        raise ValueError(f"the formulas use no colour proposition of any domain ({', '.join(COLOUR_ROLES)})")
    return best


def lifted_token(role: str, index: int) -> str:
    placeholder = PLACEHOLDER.format(index)
    return placeholder if role == REFERENT else f"{role}_{placeholder}"


@dataclass(frozen=True)
class LiftedCommand:
    """A command with its referring expressions replaced, and the colour each placeholder stands for."""

    text: str
    referents: tuple[str, ...]


def lift_command(command: str, spans: Sequence[Span]) -> LiftedCommand:
    """Replace each span of ``command`` (non-overlapping) by its placeholder or, for an object, its value."""
    referents: list[str] = []
    pieces, position = [], 0
    for span in sorted(spans, key=lambda s: s.start):
        if span.start < position:
            raise ValueError(f"spans overlap at character {span.start} of {command!r}")
        if span.kind in COLOUR_KINDS:
            if span.value not in referents:
                referents.append(span.value)
            word = PLACEHOLDER.format(referents.index(span.value) + 1)
        else:
            word = span.value
        pieces += [command[position:span.start], f" {word} "]
        position = span.end
    pieces.append(command[position:])
    return LiftedCommand(" ".join("".join(pieces).split()), tuple(referents))


def lift_formula(formula: str, referents: Sequence[str], naming: DomainNaming) -> str:
    """``formula`` with each colour proposition whose colour is a referent replaced by its lifted token."""
    out = []
    for token in formula.split():
        found = naming.role_of(token)
        if found is not None and found[0] in referents:
            colour, role = found
            token = lifted_token(role, list(referents).index(colour) + 1)
        out.append(token)
    return " ".join(out)


def fill_formula(lifted: str, referents: Sequence[str], naming: DomainNaming) -> str:
    """The propositions of ``naming``'s domain in place of the lifted tokens of ``lifted``."""
    out = []
    for token in lifted.split():
        match = _LIFTED.match(token)
        if match is not None:
            index, role = int(match["index"]), match["role"] or REFERENT
            if index > len(referents):
                raise FillError(f"{token!r}: the command names {len(referents)} colour(s), no referent {index}")
            name = naming.propositions.get((referents[index - 1], role))
            if name is None:
                what = "its own proposition" if role == REFERENT else f"role {role!r}"
                raise FillError(f"{token!r}: {naming.domain} has no {what} for {referents[index - 1]}")
            token = name
        out.append(token)
    return " ".join(out)


def formula_shape(formula: str, naming: DomainNaming) -> str:
    """``formula`` with its colours lifted in order of appearance: the shape it shares with every recolouring."""
    colours = []
    for token in formula.split():
        found = naming.role_of(token)
        if found is not None and found[0] not in colours:
            colours.append(found[0])
    return lift_formula(formula, colours, naming)


def accuracy_by_shape(references: Sequence[str], predictions: Sequence[str]) -> list[dict]:
    """Exact match per :func:`formula_shape` of the references (over the domain they use), commonest shape first."""
    try:
        naming = DomainNaming.of(domain_of(references))
    except ValueError:
        naming = None
    tally: dict[str, list[bool]] = {}
    for reference, prediction in zip(references, predictions):
        shape = formula_shape(reference, naming) if naming is not None else reference
        tally.setdefault(shape, []).append(prediction == reference)
    return [{"shape": shape, "commands": len(hits), "accuracy": sum(hits) / len(hits)}
            for shape, hits in sorted(tally.items(), key=lambda kv: (-len(kv[1]), kv[0]))]
