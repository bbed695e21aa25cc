"""An append-only log that is a value: appending makes a new log and shares the old one.

Systems keep their diagnostics (task-stack history, tick times, skill
events) in the Context. Drake copies abstract state on every update and on
every Context clone; a persistent log makes each copy O(1), and a clone's
later entries never show up in the original's log.
"""

from __future__ import annotations

from typing import Any, Iterator


class Log:
    """An immutable sequence built by :meth:`append`; iterate it oldest first."""

    __slots__ = ("_last", "_before", "_length")

    def __init__(self, last: Any = None, before: "Log | None" = None, length: int = 0):
        self._last, self._before, self._length = last, before, length

    def append(self, entry: Any) -> "Log":
        return Log(entry, self, self._length + 1)

    def last(self) -> Any:
        if not self._length:
            raise IndexError("the log is empty")
        return self._last

    def since(self, length: int) -> list[Any]:
        """The entries appended after the log had ``length`` of them, oldest first (walks only those)."""
        entries, node = [], self
        while node._length > length:
            entries.append(node._last)
            node = node._before
        return entries[::-1]

    def __len__(self) -> int:
        return self._length

    def __bool__(self) -> bool:
        return self._length > 0

    def __iter__(self) -> Iterator[Any]:
        entries, node = [], self
        while node._length:
            entries.append(node._last)
            node = node._before
        return reversed(entries)

    def __deepcopy__(self, memo) -> "Log":
        return self

    def __repr__(self) -> str:
        return f"Log({list(self)!r})"
