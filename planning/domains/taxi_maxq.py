"""Dietterich's MAXQ hierarchy of Taxi (JAIR 2000, figure 3 and section 5).

``Root`` chooses ``Get`` (ends with the passenger aboard) or ``Put`` (ends
with the passenger out of the taxi); ``Get`` chooses ``Pickup`` or
``Navigate(t)`` with ``t`` bound to the passenger's location (``t/source``),
``Put`` chooses ``Putdown`` or ``Navigate(t)`` with ``t`` bound to the
destination (``t/destination``); ``Navigate(t)`` moves ``north``, ``south``,
``east``, ``west`` until the taxi is at ``t``.

State abstractions, on the observation ``(x, y, passenger, destination,
just_picked_up)`` of :meth:`TaxiDomain.key`:

- leaf irrelevance: the moves always cost -1, so each has one ``V`` value;
  ``Pickup``'s reward depends on the taxi's cell and the passenger,
  ``Putdown``'s also on the destination;
- max node irrelevance: ``Navigate(t)`` sees only the taxi's cell;
- result distribution irrelevance: after ``Navigate(t)`` the taxi is at
  ``t``, so ``C(Get, s, Navigate)`` depends on the passenger's location
  only and ``C(Put, s, Navigate)`` on the destination (and, with a fickle
  passenger, on whether the first move that may change it is still to
  come); after ``Get`` the taxi is at the source, so ``C(Root, s, a)``
  depends on the passenger's location and destination.

Exploration decays per decision by Dietterich's cooling rates for the
Taxi experiments (Root 0.9996, Get 0.9939, Put 0.9996, Navigate 0.9879).
"""

from __future__ import annotations

from ..amdp import Invocation
from ..maxq import MAXQHierarchy, MaxNode
from .taxi import LOCATION_CELLS, LOCATION_NAMES, MOVES, PICKUP, PUTDOWN, RIDING, TaxiDomain

ROOT, GET, PUT, NAVIGATE = "root", "get", "put", "navigate"
_CELL = {name: cell for name, cell in zip(LOCATION_NAMES, LOCATION_CELLS)}


def taxi_maxq_hierarchy(domain: TaxiDomain) -> MAXQHierarchy:
    """The MAXQ graph of Taxi over ``domain``'s observation :meth:`TaxiDomain.key`."""
    get, put = Invocation(GET), Invocation(PUT)
    pickup, putdown = Invocation(PICKUP), Invocation(PUTDOWN)
    navigate = {name: Invocation(NAVIGATE, (name,)) for name in LOCATION_NAMES}
    moves = tuple(Invocation(m) for m in MOVES)

    def primitive(name: str, cell) -> MaxNode:
        return MaxNode(name, 0, action=lambda args, a=name: a, value_abstraction=cell)

    nodes = {m: primitive(m, lambda args, o: ()) for m in MOVES}
    nodes[PICKUP] = primitive(PICKUP, lambda args, o: (o[0], o[1], o[2]))
    nodes[PUTDOWN] = primitive(PUTDOWN, lambda args, o: (o[0], o[1], o[2], o[3]))

    nodes[NAVIGATE] = MaxNode(
        NAVIGATE, 1,
        terminal=lambda args, o: (o[0], o[1]) == _CELL[args[0]],
        children=lambda args, o: moves,
        abstraction=lambda args, o, child: (o[0], o[1]),
        exploration_decay=0.9879,
    )

    def get_completion(args, o, child):
        return (o[2],) if child.node == NAVIGATE else (o[0], o[1], o[2])

    nodes[GET] = MaxNode(
        GET, 2,
        terminal=lambda args, o: o[2] == RIDING or o[2] == o[3],
        children=lambda args, o: (pickup, navigate[LOCATION_NAMES[o[2]]]) if o[2] < RIDING else (pickup,),
        abstraction=get_completion,
        exploration_decay=0.9939,
    )

    def put_completion(args, o, child):
        return (o[3], o[4]) if child.node == NAVIGATE else (o[0], o[1], o[3], o[4])

    nodes[PUT] = MaxNode(
        PUT, 2,
        terminal=lambda args, o: o[2] != RIDING,
        children=lambda args, o: (putdown, navigate[LOCATION_NAMES[o[3]]]),
        abstraction=put_completion,
        exploration_decay=0.9996,
    )
    nodes[ROOT] = MaxNode(
        ROOT, 3,
        terminal=lambda args, o: o[2] == o[3],
        children=lambda args, o: (get, put),
        abstraction=lambda args, o, child: (o[2], o[3]),
        exploration_decay=0.9996,
    )
    return MAXQHierarchy(nodes, Invocation(ROOT), observe=domain.key)
