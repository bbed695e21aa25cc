"""A typed lambda calculus for logical goal conditions: terms, types, beta reduction, text form.

The meaning representation of the weakly supervised CCG semantic parser
(Williams et al., ICRA 2018; dissertation ch. 6), after the typed lambda
calculus of Zettlemoyer and Collins (UAI 2005) and Artzi and Zettlemoyer
(TACL 2013): entities ``e``, truth values ``t`` and functions between them.
It lives in the symbolic core because planning evaluates it
(:mod:`.logical_eval`) as a goal condition.

Terms are plain tuples (hashable, compared structurally, cheap to build in
the parser's chart):

- ``("c", name)``: a constant (a predicate, a relation, ``the``, an entity);
- ``("v", i)``: a variable;
- ``("l", i, type, body)``: ``lambda $i:type. body``;
- ``("a", f, x)``: ``f`` applied to ``x``.

A type is ``"e"``, ``"t"`` or ``(argument, result)``. The text form is an
s-expression, ``(near agent (the (lambda $0 e (and (chair $0) (red $0)))))``,
with curried applications written flat; :func:`parse_term` reads it back
and raises :class:`LogicError` naming the token.
"""

from __future__ import annotations

import itertools
import re
from typing import Callable, Mapping, Union

Type = Union[str, tuple]
Term = tuple
E, T = "e", "t"
ET = (E, T)

_fresh = itertools.count(1 << 20)


class LogicError(ValueError):
    """An ill-typed or unreadable term; the message names the offending part."""


def const(name: str) -> Term:
    return ("c", name)


def fresh_var() -> int:
    """A variable index no template or canonical term uses (canonical terms number from 0)."""
    return next(_fresh)


def free_vars(term: Term) -> frozenset[int]:
    tag = term[0]
    if tag == "v":
        return frozenset((term[1],))
    if tag == "c":
        return frozenset()
    if tag == "l":
        return free_vars(term[3]) - {term[1]}
    return free_vars(term[1]) | free_vars(term[2])


def substitute(term: Term, i: int, value: Term, value_free: frozenset[int]) -> Term:
    """``term[$i := value]``, renaming a binder that would capture a free variable of ``value``."""
    tag = term[0]
    if tag == "v":
        return value if term[1] == i else term
    if tag == "c":
        return term
    if tag == "a":
        return ("a", substitute(term[1], i, value, value_free), substitute(term[2], i, value, value_free))
    j, typ, body = term[1], term[2], term[3]
    if j == i:
        return term
    if j in value_free:
        k = fresh_var()
        body = substitute(body, j, ("v", k), frozenset((k,)))
        j = k
    return ("l", j, typ, substitute(body, i, value, value_free))


def beta_reduce(term: Term) -> Term:
    """The beta normal form (normal-order reduction; terms of the calculus always have one)."""
    tag = term[0]
    if tag in ("c", "v"):
        return term
    if tag == "l":
        return ("l", term[1], term[2], beta_reduce(term[3]))
    f = beta_reduce(term[1])
    if f[0] == "l":
        x = term[2]
        return beta_reduce(substitute(f[3], f[1], x, free_vars(x)))
    return ("a", f, beta_reduce(term[2]))


def canonical(term: Term) -> Term:
    """The alpha-equivalent term whose bound variables are numbered 0, 1, ... in binding order."""
    counter = itertools.count()

    def walk(t: Term, names: Mapping[int, int]) -> Term:
        tag = t[0]
        if tag == "v":
            return ("v", names.get(t[1], t[1]))
        if tag == "c":
            return t
        if tag == "a":
            return ("a", walk(t[1], names), walk(t[2], names))
        k = next(counter)
        return ("l", k, t[2], walk(t[3], {**names, t[1]: k}))

    return walk(term, {})


def apply_reduce(f: Term, x: Term) -> Term:
    """``f x`` in canonical beta normal form: the semantics of a CCG application."""
    return canonical(beta_reduce(("a", f, x)))


def compose(f: Term, g: Term, g_arg_type: Type) -> Term:
    """``lambda z. f (g z)`` in canonical beta normal form: the semantics of CCG composition."""
    z = fresh_var()
    return canonical(beta_reduce(("l", z, g_arg_type, ("a", f, ("a", g, ("v", z))))))


Signature = Callable[[str], Type]


def type_of(term: Term, signature: Signature, env: Mapping[int, Type] | None = None) -> Type:
    """The type of ``term`` under ``signature`` (constant name -> type); :class:`LogicError` if ill-typed."""
    env = env or {}
    tag = term[0]
    if tag == "c":
        return signature(term[1])
    if tag == "v":
        if term[1] not in env:
            raise LogicError(f"variable ${term[1]} is free")
        return env[term[1]]
    if tag == "l":
        return (term[2], type_of(term[3], signature, {**env, term[1]: term[2]}))
    f, x = type_of(term[1], signature, env), type_of(term[2], signature, env)
    if not isinstance(f, tuple):
        raise LogicError(f"{to_text(term[1])} of type {type_text(f)} is applied to an argument")
    if f[0] != x:
        raise LogicError(f"{to_text(term[1])} takes {type_text(f[0])}, given {to_text(term[2])} of type {type_text(x)}")
    return f[1]


def type_text(typ: Type) -> str:
    return typ if isinstance(typ, str) else f"<{type_text(typ[0])},{type_text(typ[1])}>"


def to_text(term: Term) -> str:
    """The s-expression form (applications flattened, variables ``$i``)."""
    tag = term[0]
    if tag == "c":
        return term[1]
    if tag == "v":
        return f"${term[1]}"
    if tag == "l":
        return f"(lambda ${term[1]} {type_text(term[2])} {to_text(term[3])})"
    args = []
    while term[0] == "a":
        args.append(term[2])
        term = term[1]
    return "(" + " ".join([to_text(term)] + [to_text(a) for a in reversed(args)]) + ")"


_TOKEN = re.compile(r"\(|\)|<|>|,|[^\s()<>,]+")


def parse_term(text: str) -> Term:
    """A term from its s-expression text (:func:`to_text`); :class:`LogicError` names a bad token."""
    tokens = _TOKEN.findall(text)
    pos = 0

    def peek() -> str:
        if pos >= len(tokens):
            raise LogicError(f"unexpected end of {text!r}")
        return tokens[pos]

    def take(expected: str | None = None) -> str:
        nonlocal pos
        token = peek()
        if expected is not None and token != expected:
            raise LogicError(f"expected {expected!r} at token {pos} ({token!r}) of {text!r}")
        pos += 1
        return token

    def parse_type() -> Type:
        token = take()
        if token in (E, T):
            return token
        if token != "<":
            raise LogicError(f"{token!r} is not a type (e, t or <a,b>) in {text!r}")
        a = parse_type()
        take(",")
        b = parse_type()
        take(">")
        return (a, b)

    def parse() -> Term:
        token = take()
        if token == "(":
            if peek() == "lambda":
                take()
                name = take()
                if not re.fullmatch(r"\$\d+", name):
                    raise LogicError(f"lambda needs a variable $N, got {name!r} in {text!r}")
                typ = parse_type()
                body = parse()
                take(")")
                return ("l", int(name[1:]), typ, body)
            f = parse()
            while peek() != ")":
                f = ("a", f, parse())
            take(")")
            return f
        if token in (")", "<", ">", ","):
            raise LogicError(f"unexpected {token!r} at token {pos - 1} of {text!r}")
        if token.startswith("$"):
            if not token[1:].isdigit():
                raise LogicError(f"bad variable {token!r} in {text!r}")
            return ("v", int(token[1:]))
        return ("c", token)

    term = parse()
    if pos != len(tokens):
        raise LogicError(f"trailing text after the term at token {pos} ({tokens[pos]!r}) of {text!r}")
    return term


def constants(term: Term) -> list[str]:
    """The constant names of ``term`` in reading order (with repeats)."""
    tag = term[0]
    if tag == "c":
        return [term[1]]
    if tag == "v":
        return []
    if tag == "l":
        return constants(term[3])
    return constants(term[1]) + constants(term[2])
