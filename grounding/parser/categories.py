"""CCG categories and the combinators of the parser: forward/backward application and composition.

After Steedman (2000) as used by Zettlemoyer and Collins (UAI 2005) and
Artzi and Zettlemoyer (TACL 2013): an atomic category (``S`` a goal
condition, ``NP`` an entity, ``N`` and ``PP`` predicates over entities) or
``X/Y`` (wants a ``Y`` on its right) and ``X\\Y`` (on its left). A complex
category is the tuple ``(result, slash, argument)``; its semantic type
follows from its parts (:func:`semantic_type`).

The combinators return the combined category and semantics (beta reduced,
canonical), or None when the categories do not combine:

- ``X/Y  Y  => X`` (``>``) and ``Y  X\\Y  => X`` (``<``): ``f x``;
- ``X/Y  Y/Z  => X/Z`` (``>B``) and ``Y\\Z  X\\Y  => X\\Z`` (``<B``): ``lambda z. f (g z)``.
"""

from __future__ import annotations

from typing import Union

from ...planning.logical_form import E, ET, T, LogicError, Term, Type, apply_reduce, compose

Category = Union[str, tuple]
S, NP, N, PP = "S", "NP", "N", "PP"
ATOMIC_TYPES: dict[str, Type] = {S: T, NP: E, N: ET, PP: ET}
FORWARD, BACKWARD = "/", "\\"


def semantic_type(cat: Category) -> Type:
    if isinstance(cat, str):
        return ATOMIC_TYPES[cat]
    return (semantic_type(cat[2]), semantic_type(cat[0]))


def category_text(cat: Category) -> str:
    if isinstance(cat, str):
        return cat
    left = category_text(cat[0])
    right = category_text(cat[2])
    left = f"({left})" if not isinstance(cat[0], str) else left
    right = f"({right})" if not isinstance(cat[2], str) else right
    return f"{left}{cat[1]}{right}"


def parse_category(text: str) -> Category:
    """A category from its text (``(S/PP)/NP``); slashes associate to the left."""
    pos = 0

    def atom() -> Category:
        nonlocal pos
        if pos < len(text) and text[pos] == "(":
            pos += 1
            cat = expr()
            if pos >= len(text) or text[pos] != ")":
                raise LogicError(f"unbalanced parenthesis in category {text!r}")
            pos += 1
            return cat
        for name in sorted(ATOMIC_TYPES, key=len, reverse=True):
            if text.startswith(name, pos):
                pos += len(name)
                return name
        raise LogicError(f"no category at position {pos} of {text!r}")

    def expr() -> Category:
        nonlocal pos
        cat = atom()
        while pos < len(text) and text[pos] in (FORWARD, BACKWARD):
            slash = text[pos]
            pos += 1
            cat = (cat, slash, atom())
        return cat

    cat = expr()
    if pos != len(text):
        raise LogicError(f"trailing text in category {text!r} at position {pos}")
    return cat


def forward_apply(lc: Category, ls: Term, rc: Category, rs: Term):
    if isinstance(lc, tuple) and lc[1] == FORWARD and lc[2] == rc:
        return lc[0], apply_reduce(ls, rs)
    return None


def backward_apply(lc: Category, ls: Term, rc: Category, rs: Term):
    if isinstance(rc, tuple) and rc[1] == BACKWARD and rc[2] == lc:
        return rc[0], apply_reduce(rs, ls)
    return None


def forward_compose(lc: Category, ls: Term, rc: Category, rs: Term):
    if (isinstance(lc, tuple) and lc[1] == FORWARD and isinstance(rc, tuple) and rc[1] == FORWARD
            and lc[2] == rc[0]):
        return (lc[0], FORWARD, rc[2]), compose(ls, rs, semantic_type(rc[2]))
    return None


def backward_compose(lc: Category, ls: Term, rc: Category, rs: Term):
    if (isinstance(lc, tuple) and lc[1] == BACKWARD and isinstance(rc, tuple) and rc[1] == BACKWARD
            and rc[2] == lc[0]):
        return (rc[0], BACKWARD, lc[2]), compose(rs, ls, semantic_type(lc[2]))
    return None


COMBINATORS = {">": forward_apply, "<": backward_apply, ">B": forward_compose, "<B": backward_compose}
